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
