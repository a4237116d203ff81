# Benchmarks: built with the project, never run by the default ctest suite.
# Run them with: build/bin/geometry_bench
add_executable(geometry_bench geometry_bench.cpp)
target_link_libraries(geometry_bench PRIVATE swarm_monitor_core GTest::gtest_main)
# Everything the monitor computes per sample, at 100, 300 and 1,000 robots:
# build/bin/sample_bench (SWARM_BENCH_POSES=run/poses.csv adds a real run's last sample)
add_executable(sample_bench sample_bench.cpp)
target_link_libraries(sample_bench PRIVATE swarm_monitor_core GTest::gtest_main)

# The floor: a lockstep run in one process without DDS, records identical to swarm run's.
# build/bin/swarm_floor [SCENARIO.yaml] [--robots N] [--steps T] [--seed S] [--set k=v ...] --out DIR
add_executable(swarm_floor floor.cpp)
target_link_libraries(swarm_floor PRIVATE swarm_world_core swarm_agent_core swarm_monitor_core swarm_scenario swarm_common swarm_run_folder CLI11::CLI11 nlohmann_json::nlohmann_json swarm_warnings)

# The anchor of an agent's cost: a bare Cyclone participant configured as agents are
# (start-up CPU, idle CPU per second): build/bin/bare_participant [--runs N] [--idle-s S]
add_executable(bare_participant bare_participant.c)
target_link_libraries(bare_participant PRIVATE CycloneDDS::ddsc)
