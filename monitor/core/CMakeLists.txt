add_library(swarm_monitor_core STATIC geometry.cpp connectivity.cpp metrics.cpp measures.cpp recorder.cpp run_state.cpp database.cpp watch_line.cpp intake.cpp recording.cpp)
target_include_directories(swarm_monitor_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_monitor_core
  PUBLIC Eigen3::Eigen swarm_scenario swarm_run_folder SQLite::SQLite3
  PRIVATE nlohmann_json::nlohmann_json swarm_warnings)
