add_executable(scenario_test scenario_test.cpp)
target_link_libraries(scenario_test PRIVATE swarm_scenario GTest::gtest_main swarm_warnings)
gtest_discover_tests(scenario_test)

add_executable(scenario_algorithms_test algorithm_keys_test.cpp)
target_link_libraries(scenario_algorithms_test PRIVATE swarm_scenario GTest::gtest_main swarm_warnings)
gtest_discover_tests(scenario_algorithms_test)
target_compile_definitions(scenario_algorithms_test PRIVATE SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

# The fault timeline's parser.
add_executable(scenario_faults_test faults_test.cpp)
target_link_libraries(scenario_faults_test PRIVATE swarm_scenario GTest::gtest_main swarm_warnings)
target_compile_definitions(scenario_faults_test PRIVATE SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
gtest_discover_tests(scenario_faults_test)

# The checked YAML input path and a seeded mutation fuzz of the scenario and fault readers.
add_executable(yaml_input_test yaml_input_test.cpp)
target_link_libraries(yaml_input_test PRIVATE swarm_scenario yaml-cpp GTest::gtest_main swarm_warnings)
target_compile_definitions(yaml_input_test PRIVATE SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
gtest_discover_tests(yaml_input_test)

# Provenance of a record (summary.json's version, commit, command, started_at, host).
add_executable(provenance_test provenance_test.cpp)
target_link_libraries(provenance_test PRIVATE swarm_provenance GTest::gtest_main swarm_warnings)
target_compile_definitions(provenance_test PRIVATE SWARM_PROJECT_VERSION="${PROJECT_VERSION}")
gtest_discover_tests(provenance_test)

# The key table: struct defaults, reader, writer, default.yaml and validate() agree with it.
add_executable(scenario_keys_test keys_test.cpp)
target_link_libraries(scenario_keys_test PRIVATE swarm_scenario yaml-cpp GTest::gtest_main swarm_warnings)
target_compile_definitions(scenario_keys_test PRIVATE SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
gtest_discover_tests(scenario_keys_test)
