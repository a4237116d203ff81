# swarm_view: the web view of runs (cpp-httplib from Debian's libcpp-httplib-dev).
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(swarm_view_core STATIC replay.cpp live.cpp)
target_include_directories(swarm_view_core PUBLIC ${PROJECT_SOURCE_DIR}/deploy)
target_link_libraries(swarm_view_core PUBLIC swarm_scenario swarm_dds nlohmann_json::nlohmann_json PRIVATE SQLite::SQLite3 swarm_warnings)
add_executable(swarm_view main.cpp)
target_link_libraries(swarm_view PRIVATE swarm_view_core swarm_common PkgConfig::HTTPLIB CLI11::CLI11 swarm_warnings)
# The page (plain JavaScript, no CDN) beside the executable, where swarm_view looks for it.
foreach(f index.html view.js view.css)
  configure_file(page/${f} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/swarm_view_page/${f} COPYONLY)
endforeach()

# The view in a real browser (Debian's chromium, puppeteer-core from npm in
# test/node_modules, installed by deploy/install_deps.sh); skipped (77) without them.
if(SWARM_BUILD_TESTS)
  find_program(SWARM_NODE node)
  if(SWARM_NODE)
    add_test(NAME view_browser_test
             COMMAND ${SWARM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/view_test.js
                     --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --tmp ${CMAKE_BINARY_DIR}/test-runs/view)
    set_tests_properties(view_browser_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 900 SKIP_RETURN_CODE 77)
  endif()
endif()
