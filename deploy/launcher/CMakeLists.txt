# swarm evolve's GA core (pure functions) and the child-process helper it shares with swarm run.
add_library(swarm_evolve_core STATIC evolve.cpp process.cpp)
target_include_directories(swarm_evolve_core PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_evolve_core PUBLIC swarm_scenario PRIVATE swarm_agent_core yaml-cpp nlohmann_json::nlohmann_json swarm_warnings)

add_executable(swarm main.cpp run.cpp cyclone_config.cpp)
target_include_directories(swarm PRIVATE ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm PRIVATE swarm_evolve_core swarm_scenario CLI11::CLI11 nlohmann_json::nlohmann_json swarm_warnings)
