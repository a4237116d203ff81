# swarm sweep: the pure core (the sweep file, the grid, results and cell
# statistics; unit-tested without processes) and the part that runs `swarm run`s.
find_package(SQLite3 REQUIRED)
add_library(swarm_sweep_core STATIC sweep.cpp slurm.cpp)
target_include_directories(swarm_sweep_core PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_sweep_core PUBLIC swarm_scenario PRIVATE swarm_monitor_core yaml-cpp nlohmann_json::nlohmann_json swarm_warnings)

add_library(swarm_sweep STATIC runner.cpp slurm_run.cpp store.cpp)
target_include_directories(swarm_sweep PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_sweep PUBLIC swarm_sweep_core swarm_run_folder PRIVATE swarm_process swarm_provenance swarm_common swarm_scenario yaml-cpp SQLite::SQLite3 nlohmann_json::nlohmann_json
                      CLI11::CLI11 swarm_warnings)
