add_executable(swarm main.cpp run.cpp process.cpp cyclone_config.cpp)
target_include_directories(swarm PRIVATE ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm PRIVATE swarm_scenario CLI11::CLI11 nlohmann_json::nlohmann_json swarm_warnings)
