# swarm run's supervision rules with a fake clock and scripted child exits (no processes).
add_executable(launcher_supervisor_test supervisor_test.cpp)
target_link_libraries(launcher_supervisor_test PRIVATE swarm_supervisor GTest::gtest_main swarm_warnings)
gtest_discover_tests(launcher_supervisor_test)

# common/progress.hpp: rate, ETA and the plain line's cadence (swarm run's and swarm sweep's progress).
add_executable(progress_test progress_test.cpp)
target_link_libraries(progress_test PRIVATE swarm_common GTest::gtest_main swarm_warnings)
gtest_discover_tests(progress_test)

# common/suggest.hpp: "did you mean" for commands and scenario keys.
add_executable(suggest_test suggest_test.cpp)
target_link_libraries(suggest_test PRIVATE swarm_common GTest::gtest_main swarm_warnings)
gtest_discover_tests(suggest_test)
# The run's secret and the HMAC marks of its writers and hellos (no DDS entity).
add_executable(vouch_test vouch_test.cpp)
target_link_libraries(vouch_test PRIVATE swarm_dds GTest::gtest_main swarm_warnings)
gtest_discover_tests(vouch_test)
# swarm view's Host header check against DNS rebinding (header-only, deploy/view/host_check.hpp).
add_executable(view_host_test view_host_test.cpp)
target_include_directories(view_host_test PRIVATE ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(view_host_test PRIVATE GTest::gtest_main swarm_warnings)
gtest_discover_tests(view_host_test)

# Whole text files (read, write atomically) and CSV rows: idl/common/common/text_file.hpp, csv.hpp.
add_executable(text_file_test text_file_test.cpp csv_test.cpp)
target_link_libraries(text_file_test PRIVATE swarm_common GTest::gtest_main swarm_warnings)
gtest_discover_tests(text_file_test)
# deploy/process/fork_server.hpp's pure part: the fork request's encoding and request_for.
add_executable(fork_request_test fork_request_test.cpp)
target_link_libraries(fork_request_test PRIVATE swarm_process GTest::gtest_main swarm_warnings)
gtest_discover_tests(fork_request_test)
# common/run_folder.hpp: every file's name (and the README's table of them), summary.json, progress, world_stats.json.
add_executable(run_folder_test run_folder_test.cpp)
target_compile_definitions(run_folder_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(run_folder_test PRIVATE swarm_run_folder GTest::gtest_main swarm_warnings)
gtest_discover_tests(run_folder_test)
