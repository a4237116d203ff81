# Header-only pieces every process shares: exit codes, SWARM_ASSERT, kPi.
add_library(swarm_common INTERFACE)
target_include_directories(swarm_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)

# Wire types: idlc generates C; it must be compiled as C.
idlc_generate(TARGET swarm_idl FILES swarm.idl)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds/dds.cpp)
  add_library(swarm_dds STATIC dds/dds.cpp)
  target_include_directories(swarm_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(swarm_dds PUBLIC swarm_idl swarm_common CycloneDDS::ddsc PRIVATE swarm_warnings)
endif()
