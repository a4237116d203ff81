# swarm evolve's GA core: configuration, fitness, selection, crossover, mutation, records.
add_executable(evolve_test evolve_test.cpp)
target_link_libraries(evolve_test PRIVATE swarm_evolve GTest::gtest_main swarm_warnings)
gtest_discover_tests(evolve_test)
# deploy/EVOLVE.yaml, the shipped example, loads.
add_executable(evolve_example_test evolve_example_test.cpp)
target_link_libraries(evolve_example_test PRIVATE swarm_evolve GTest::gtest_main swarm_warnings)
target_compile_definitions(evolve_example_test PRIVATE SWARM_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
gtest_discover_tests(evolve_example_test)
