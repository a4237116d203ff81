# run.sqlite (Debian libsqlite3-dev).
find_package(SQLite3 REQUIRED)
add_subdirectory(core)
add_executable(monitor main.cpp dds/monitor_node.cpp)
target_link_libraries(monitor PRIVATE swarm_monitor_core swarm_dds swarm_scenario CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json swarm_warnings)
# swarm_watch RUN_DIR: the live measures of a run on one terminal line.
add_executable(swarm_watch watch_main.cpp dds/watch_node.cpp)
target_link_libraries(swarm_watch PRIVATE swarm_monitor_core swarm_run_folder swarm_dds CLI11::CLI11 nlohmann_json::nlohmann_json swarm_warnings)
# measures.json: the measures' table (monitor --measures-json) beside the binaries, where the
# reports (deploy/python/swarm_measures.py) read it, and in swarm view's page.
add_custom_command(TARGET monitor POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_view_page
  COMMAND sh -c "\"$<TARGET_FILE:monitor>\" --measures-json > \"${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/measures.json\""
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/measures.json
          ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_view_page/measures.json
  VERBATIM)
