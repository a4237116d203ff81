# run.sqlite (Debian libsqlite3-dev).
find_package(SQLite3 REQUIRED)
add_subdirectory(core)
add_executable(monitor main.cpp dds/monitor_node.cpp)
target_link_libraries(monitor PRIVATE swarm_monitor_core swarm_dds swarm_scenario CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json swarm_warnings)
# swarm_watch RUN_DIR: the live measures of a run on one terminal line.
add_executable(swarm_watch watch_main.cpp dds/watch_node.cpp)
target_link_libraries(swarm_watch PRIVATE swarm_monitor_core swarm_dds swarm_launcher_core CLI11::CLI11 nlohmann_json::nlohmann_json swarm_warnings)
