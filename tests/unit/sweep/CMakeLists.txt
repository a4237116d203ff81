# swarm sweep's pure core: the sweep file, the grid, results.csv and cells.csv.
add_executable(sweep_core_test sweep_test.cpp)
target_link_libraries(sweep_core_test PRIVATE swarm_sweep_core swarm_sweep GTest::gtest_main swarm_warnings)
target_compile_definitions(sweep_core_test PRIVATE SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
gtest_discover_tests(sweep_core_test)
