# The placement of a run's agents: the Slurm node list and its hosts (pure).
add_executable(placement_slurm_test slurm_nodes_test.cpp)
target_link_libraries(placement_slurm_test PRIVATE swarm_placement_core GTest::gtest_main swarm_warnings)
gtest_discover_tests(placement_slurm_test)
