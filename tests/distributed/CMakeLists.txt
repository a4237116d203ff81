# A swarm spread over several hosts (swarm run --distributed, swarm agents).
include(GoogleTest)

# Id specs, the distributed Cyclone XML, distributed.json, the agent fleet.
add_executable(launcher_distributed_test launcher_distributed_test.cpp)
target_link_libraries(launcher_distributed_test PRIVATE swarm_launcher_core GTest::gtest_main swarm_warnings)
gtest_discover_tests(launcher_distributed_test)

# swarm agents and swarm run --distributed over real processes on loopback: bad input, a split run.
add_executable(agents_integration_test ${PROJECT_SOURCE_DIR}/tests/integration/harness.cpp agents_test.cpp)
target_include_directories(agents_integration_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_link_libraries(agents_integration_test PRIVATE swarm_scenario nlohmann_json::nlohmann_json GTest::gtest_main swarm_warnings)
target_compile_definitions(agents_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(agents_integration_test swarm world_server robot_agent monitor)
gtest_discover_tests(agents_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)

# Three network namespaces (world host, two agent hosts): a split run equals a
# local one, under 20 % UDP loss too, and a cut link loses exactly its robots.
# Root only: skipped (77) elsewhere.
add_test(NAME netns_distributed_test
         COMMAND ${PROJECT_SOURCE_DIR}/deploy/netns/netns_run.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_BINARY_DIR}/test-runs/netns)
set_tests_properties(netns_distributed_test PROPERTIES
  LABELS "integration;netns" RUN_SERIAL TRUE TIMEOUT 240 SKIP_RETURN_CODE 77)
# The same with case b, 20 % UDP loss on one agent host (flaky here: deploy/netns/netns_run.sh says why).
add_test(NAME netns_loss_test
         COMMAND ${CMAKE_COMMAND} -E env NETNS_LOSS=1 ${PROJECT_SOURCE_DIR}/deploy/netns/netns_run.sh
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_BINARY_DIR}/test-runs/netns-loss)
set_tests_properties(netns_loss_test PROPERTIES
  LABELS "long;netns" RUN_SERIAL TRUE TIMEOUT 240 SKIP_RETURN_CODE 77)

# swarm run --hosts: the hosts file and the id split (unit), bad hosts files on the command line.
add_executable(hosts_test hosts_test.cpp)
target_link_libraries(hosts_test PRIVATE swarm_launcher_core GTest::gtest_main swarm_warnings)
gtest_discover_tests(hosts_test)
add_test(NAME hosts_cli_test
         COMMAND ${PROJECT_SOURCE_DIR}/tests/distributed/hosts_cli_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_BINARY_DIR}/test-runs/hosts-cli)
set_tests_properties(hosts_cli_test PROPERTIES LABELS integration TIMEOUT 60)

# swarm run --hosts over real SSH: an sshd per agent namespace (keys made by the
# test), records equal a one-host run, Ctrl-C / the launcher's death / an sshd
# down leave nothing running, --allow-missing loses that host's robots. Root only: skipped (77) elsewhere.
add_test(NAME netns_hosts_test
         COMMAND ${PROJECT_SOURCE_DIR}/deploy/netns/netns_hosts.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_BINARY_DIR}/test-runs/netns-hosts)
set_tests_properties(netns_hosts_test PROPERTIES
  LABELS "integration;netns" RUN_SERIAL TRUE TIMEOUT 240 SKIP_RETURN_CODE 77)
