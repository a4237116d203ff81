# The launcher's pieces for spreading a run over hosts (unit-tested): Cyclone
# configuration, id specs, distributed.json, the agent fleet, `swarm agents`.
# Process faults (orders.cpp) and live faults (fault_cli.cpp) are the launcher's DDS edge.
find_package(OpenSSL REQUIRED)
add_library(swarm_launcher_core STATIC cyclone_config.cpp ids.cpp fleet.cpp agents.cpp orders.cpp fault_cli.cpp security.cpp hosts.cpp)
target_include_directories(swarm_launcher_core PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_launcher_core PUBLIC swarm_process swarm_scenario swarm_dds swarm_run_folder PRIVATE nlohmann_json::nlohmann_json yaml-cpp OpenSSL::Crypto ${CMAKE_DL_LIBS} swarm_warnings)

# swarm run's supervision rules (pure: no processes, no clock; unit-tested in tests/unit/launcher).
add_library(swarm_supervisor STATIC supervisor.cpp)
target_include_directories(swarm_supervisor PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_supervisor PUBLIC swarm_common PRIVATE swarm_warnings)

# swarm run's edge: set-up, how children start, the supervision loop, the summary.
add_executable(swarm main.cpp run.cpp run_setup.cpp launch.cpp run_summary.cpp export_mcap.cpp
               ${PROJECT_SOURCE_DIR}/deploy/placement/remote.cpp ${PROJECT_SOURCE_DIR}/deploy/placement/placement.cpp)
target_include_directories(swarm PRIVATE ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm PRIVATE swarm_placement_core swarm_provenance swarm_sweep swarm_launcher_core swarm_supervisor swarm_evolve swarm_scenario CLI11::CLI11 nlohmann_json::nlohmann_json swarm_warnings)
