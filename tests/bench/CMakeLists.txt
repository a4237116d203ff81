# Benchmarks: built with the project, never run by the default ctest suite.
# Run them with: build/bin/geometry_bench
add_executable(geometry_bench geometry_bench.cpp)
target_link_libraries(geometry_bench PRIVATE swarm_monitor_core GTest::gtest_main)
