# swarm evolve: the genetic algorithm of evolution-beta over real `swarm run`
# children (its GA core is pure functions, unit-tested in tests/unit/evolve).
# It reads genomes with the agents' own rule (common/genome.hpp, swarm_common)
# and starts its runs with deploy/process's set of children (process/children.hpp).
add_library(swarm_evolve STATIC evolve.cpp)
target_include_directories(swarm_evolve PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_evolve PUBLIC swarm_scenario PRIVATE swarm_process swarm_run_folder swarm_common yaml-cpp nlohmann_json::nlohmann_json swarm_warnings)
