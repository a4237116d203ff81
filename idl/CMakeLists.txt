# Header-only pieces every process shares: exit codes, SWARM_ASSERT, kPi.
add_library(swarm_common INTERFACE)
target_include_directories(swarm_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)

# Provenance (version, commit, command line, start time, host) for summary.json
# and --version. The commit is read at configure time; CMake configures again
# when the checked-out commit changes.
find_package(Git QUIET)
set(SWARM_GIT_COMMIT unknown)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _swarm_commit
                  RESULT_VARIABLE _swarm_git_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_swarm_git_rc EQUAL 0 AND _swarm_commit)
    set(SWARM_GIT_COMMIT ${_swarm_commit})
    # Configure again when HEAD moves (a commit, a checkout): HEAD and the branch it names.
    execute_process(COMMAND ${GIT_EXECUTABLE} symbolic-ref -q HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE _swarm_ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    foreach(_what HEAD ${_swarm_ref})
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --path-format=absolute --git-path ${_what}
                      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _swarm_path
                      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(_swarm_path AND EXISTS ${_swarm_path})
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_swarm_path})
      endif()
    endforeach()
  endif()
endif()
configure_file(common/build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/common/build_info.hpp @ONLY)
add_library(swarm_provenance STATIC common/src/provenance.cpp)
target_include_directories(swarm_provenance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(swarm_provenance PUBLIC nlohmann_json::nlohmann_json PRIVATE swarm_warnings)

# Wire types: idlc generates C; it must be compiled as C.
idlc_generate(TARGET swarm_idl FILES swarm.idl)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds/dds.cpp)
  add_library(swarm_dds STATIC dds/dds.cpp)
  target_include_directories(swarm_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(swarm_dds PUBLIC swarm_idl swarm_common CycloneDDS::ddsc PRIVATE swarm_warnings)
endif()
