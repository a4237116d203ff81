# swarm_view: the web view of runs (cpp-httplib from Debian's libcpp-httplib-dev).
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(swarm_view_core STATIC replay.cpp live.cpp)
target_include_directories(swarm_view_core PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_view_core PUBLIC swarm_scenario swarm_dds swarm_run_folder nlohmann_json::nlohmann_json PRIVATE swarm_monitor_core SQLite::SQLite3 swarm_warnings)
add_executable(swarm_view main.cpp)
target_link_libraries(swarm_view PRIVATE swarm_view_core swarm_run_folder swarm_common PkgConfig::HTTPLIB CLI11::CLI11 swarm_warnings)
# The page (plain JavaScript, no CDN) beside the executable, where swarm_view looks for it.
foreach(f index.html view.js view.css)
  configure_file(page/${f} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_view_page/${f} COPYONLY)
endforeach()

# Its browser test (view_browser_test) is registered in tests/integration/CMakeLists.txt.
