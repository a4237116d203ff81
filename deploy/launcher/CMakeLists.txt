# swarm evolve's GA core (pure functions) and the child-process helper it shares with swarm run.
add_library(swarm_evolve_core STATIC evolve.cpp process.cpp)
target_include_directories(swarm_evolve_core PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_evolve_core PUBLIC swarm_scenario PRIVATE swarm_agent_core yaml-cpp nlohmann_json::nlohmann_json swarm_warnings)

# The launcher's pieces for spreading a run over hosts (unit-tested): Cyclone
# configuration, id specs, distributed.json, the agent fleet, `swarm agents`.
# Process faults (orders.cpp) and live faults (fault_cli.cpp) are the launcher's DDS edge.
find_package(OpenSSL REQUIRED)
add_library(swarm_launcher_core STATIC cyclone_config.cpp ids.cpp fleet.cpp agents.cpp orders.cpp fault_cli.cpp security.cpp)
target_include_directories(swarm_launcher_core PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_launcher_core PUBLIC swarm_evolve_core swarm_scenario swarm_dds PRIVATE nlohmann_json::nlohmann_json OpenSSL::Crypto ${CMAKE_DL_LIBS} swarm_warnings)

add_executable(swarm main.cpp run.cpp export_mcap.cpp)
target_include_directories(swarm PRIVATE ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm PRIVATE swarm_provenance swarm_launcher_core swarm_evolve_core swarm_scenario CLI11::CLI11 nlohmann_json::nlohmann_json swarm_warnings)
