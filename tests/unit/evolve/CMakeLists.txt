# swarm evolve's GA core: configuration, fitness, selection, crossover, mutation, records.
add_executable(evolve_test evolve_test.cpp)
target_link_libraries(evolve_test PRIVATE swarm_evolve GTest::gtest_main swarm_warnings)
gtest_discover_tests(evolve_test)
