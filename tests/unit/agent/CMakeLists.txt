add_executable(agent_controller_test controller_test.cpp)
target_link_libraries(agent_controller_test PRIVATE swarm_agent_core GTest::gtest_main swarm_warnings)
gtest_discover_tests(agent_controller_test)

add_executable(agent_algorithms_test algorithms_test.cpp)
target_link_libraries(agent_algorithms_test PRIVATE swarm_agent_core GTest::gtest_main swarm_warnings)
gtest_discover_tests(agent_algorithms_test)

# The readings of the thesis as scenario keys (readings.*), as the controller applies them.
add_executable(agent_readings_test readings_test.cpp)
target_link_libraries(agent_readings_test PRIVATE swarm_agent_core GTest::gtest_main swarm_warnings)
gtest_discover_tests(agent_readings_test)
# The robot SDK and its example controller, without DDS.
add_executable(agent_sdk_test sdk_test.cpp)
target_link_libraries(agent_sdk_test PRIVATE swarm_sdk GTest::gtest_main swarm_warnings)
gtest_discover_tests(agent_sdk_test)
