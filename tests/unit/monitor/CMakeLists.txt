add_executable(monitor_core_test graph_test.cpp connectivity_test.cpp area_test.cpp shape_test.cpp metrics_test.cpp record_test.cpp
  watch_line_test.cpp recording_test.cpp)
target_link_libraries(monitor_core_test PRIVATE swarm_monitor_core GTest::gtest_main Boost::graph nlohmann_json::nlohmann_json swarm_warnings)
gtest_discover_tests(monitor_core_test)
