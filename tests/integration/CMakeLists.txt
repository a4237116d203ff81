add_executable(rogue_agent rogue_agent.cpp)
target_link_libraries(rogue_agent PRIVATE swarm_dds)

add_executable(integration_test harness.cpp run_test.cpp)
target_link_libraries(integration_test PRIVATE swarm_scenario nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(integration_test PRIVATE ${PROJECT_SOURCE_DIR}/deploy)
target_compile_definitions(integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(integration_test swarm world_server robot_agent monitor rogue_agent)
# Real processes over real DDS: one test at a time, so runs do not starve each other.
gtest_discover_tests(integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)
