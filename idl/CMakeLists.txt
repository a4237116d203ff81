# The version and commit every binary prints (--version), baked at configure
# time: the CMake project version and `git rev-parse --short HEAD` ("unknown"
# when the sources are not their own git checkout). Re-configures when HEAD moves.
set(SWARM_COMMIT unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --show-toplevel
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _swarm_top
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _swarm_rc)
  file(REAL_PATH "${PROJECT_SOURCE_DIR}" _swarm_src)
  if(_swarm_rc EQUAL 0 AND _swarm_top)
    file(REAL_PATH "${_swarm_top}" _swarm_top)
  endif()
  if(_swarm_rc EQUAL 0 AND _swarm_top STREQUAL _swarm_src)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _swarm_commit
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _swarm_rc)
    if(_swarm_rc EQUAL 0 AND _swarm_commit)
      set(SWARM_COMMIT ${_swarm_commit})
    endif()
    # HEAD itself, the branch it points to, and packed-refs: a commit re-runs the configure step.
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --git-path HEAD --symbolic-full-name HEAD
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _swarm_paths
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    string(REPLACE "\n" ";" _swarm_paths "${_swarm_paths}")
    list(GET _swarm_paths 0 _swarm_head)
    set(_swarm_watch "${_swarm_head}")
    list(LENGTH _swarm_paths _swarm_n)
    if(_swarm_n GREATER 1)
      list(GET _swarm_paths 1 _swarm_ref)
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --git-path "${_swarm_ref}" --git-path packed-refs
                      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _swarm_refs
                      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      string(REPLACE "\n" ";" _swarm_refs "${_swarm_refs}")
      list(APPEND _swarm_watch ${_swarm_refs})
    endif()
    foreach(_f IN LISTS _swarm_watch)
      get_filename_component(_f "${_f}" ABSOLUTE BASE_DIR ${PROJECT_SOURCE_DIR})
      if(EXISTS "${_f}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_f}")
      endif()
    endforeach()
  endif()
endif()
configure_file(common/version/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp @ONLY)
# swarm_report.py (not compiled) reads the same two values from beside itself.
file(CONFIGURE OUTPUT ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_version.txt CONTENT "@PROJECT_VERSION@ @SWARM_COMMIT@\n" @ONLY)
add_library(swarm_version STATIC ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
target_include_directories(swarm_version PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)

# Header-only pieces every process shares: exit codes, SWARM_ASSERT, kPi, the
# command-line conventions (common/cli.hpp, over CLI11) and the version.
add_library(swarm_common INTERFACE)
target_include_directories(swarm_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(swarm_common INTERFACE swarm_version)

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

# The run folder (common/run_folder.hpp): the name of every file, and the formats
# of summary.json, progress and world_stats.json, for every process and tool.
add_library(swarm_run_folder STATIC common/src/run_folder.cpp)
target_include_directories(swarm_run_folder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(swarm_run_folder PUBLIC nlohmann_json::nlohmann_json PRIVATE swarm_warnings)

# The run's secret and the HMAC tags that vouch for its writers (common/vouch.hpp).
find_package(OpenSSL REQUIRED)
add_library(swarm_vouch STATIC common/src/vouch.cpp)
target_include_directories(swarm_vouch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(swarm_vouch PRIVATE OpenSSL::Crypto swarm_warnings)

# Wire types: idlc generates C; it must be compiled as C.
idlc_generate(TARGET swarm_idl FILES swarm.idl)
add_library(swarm_dds STATIC dds/dds.cpp)
target_include_directories(swarm_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_dds PUBLIC swarm_idl swarm_common swarm_vouch swarm_run_folder CycloneDDS::ddsc PRIVATE swarm_warnings)
