# The SDK as an installed package: `cmake --install BUILD --prefix P --component sdk`
# puts the headers a controller includes under P/include/swarm, the static
# libraries under P/lib/swarm, a CMake package (find_package(swarm) ->
# swarm::sdk) under P/lib/cmake/swarm and a pkg-config file under
# P/lib/pkgconfig. The package is written by hand rather than exported:
# idlc_generate's target carries its generated sources as interface sources,
# which install(EXPORT) refuses; the SDK's libraries are listed here instead.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# In dependency order: what the linker reads first needs what follows.
set(SWARM_SDK_TARGETS swarm_sdk swarm_agent_edge swarm_agent_core swarm_scenario swarm_dds swarm_vouch swarm_process swarm_version)
set(SWARM_SDK_LIBDIR ${CMAKE_INSTALL_LIBDIR}/swarm)
set(SWARM_SDK_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/swarm)
set(SWARM_SDK_LIBS ${SWARM_SDK_TARGETS})
set(SWARM_PC_LIBS "")
foreach(t IN LISTS SWARM_SDK_TARGETS)
  string(APPEND SWARM_PC_LIBS " -l${t}")
endforeach()
string(STRIP "${SWARM_PC_LIBS}" SWARM_PC_LIBS)
# Relative paths from the installed files back to the prefix, so that the
# prefix can be chosen at install time (cmake --install --prefix).
file(RELATIVE_PATH SWARM_CONFIG_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/cmake/swarm" "/p")
file(RELATIVE_PATH SWARM_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")

install(TARGETS ${SWARM_SDK_TARGETS} ARCHIVE DESTINATION ${SWARM_SDK_LIBDIR} COMPONENT sdk)
# The headers swarm_sdk.hpp reaches, in the tree's layout (the include lines stay as they are).
install(FILES ${PROJECT_SOURCE_DIR}/robot_agent/sdk/swarm_sdk.hpp DESTINATION ${SWARM_SDK_INCLUDEDIR}/robot_agent/sdk COMPONENT sdk)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robot_agent/core/ DESTINATION ${SWARM_SDK_INCLUDEDIR}/robot_agent/core
        COMPONENT sdk FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_SOURCE_DIR}/robot_agent/dds/agent_main.hpp ${PROJECT_SOURCE_DIR}/robot_agent/dds/agent_node.hpp
        DESTINATION ${SWARM_SDK_INCLUDEDIR}/robot_agent/dds COMPONENT sdk)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/scenario/ DESTINATION ${SWARM_SDK_INCLUDEDIR}/scenario
        COMPONENT sdk FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/common/common/ DESTINATION ${SWARM_SDK_INCLUDEDIR}/common
        COMPONENT sdk FILES_MATCHING PATTERN "*.hpp")

configure_file(swarmConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/swarmConfig.cmake @ONLY)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/swarmConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/swarmConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/swarmConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swarm COMPONENT sdk)
configure_file(swarm.pc.in ${CMAKE_CURRENT_BINARY_DIR}/swarm.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/swarm.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT sdk)
