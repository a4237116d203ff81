add_subdirectory(core)
add_executable(world_server main.cpp dds/world_node.cpp dds/convert.cpp dds/discovery.cpp dds/fault_desk.cpp
                            dds/run_files.cpp dds/shards.cpp dds/view_stream.cpp)
target_link_libraries(world_server PRIVATE swarm_world_core swarm_dds swarm_run_folder swarm_scenario yaml-cpp CLI11::CLI11 spdlog::spdlog swarm_warnings)
