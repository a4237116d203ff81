add_executable(rogue_agent rogue_agent.cpp)
target_link_libraries(rogue_agent PRIVATE swarm_dds)
add_executable(forger forger.cpp)
target_link_libraries(forger PRIVATE swarm_dds)
# DDS Security: a participant that tries what its credentials (none, or an agent's) do not allow.
add_executable(intruder intruder.cpp)
target_link_libraries(intruder PRIVATE swarm_dds)

add_executable(integration_test harness.cpp run_test.cpp)
target_link_libraries(integration_test PRIVATE swarm_scenario nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(integration_test PRIVATE ${PROJECT_SOURCE_DIR}/deploy)
target_compile_definitions(integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(integration_test swarm world_server robot_agent monitor rogue_agent forger)
# Real processes over real DDS: one test at a time, so runs do not starve each other.
gtest_discover_tests(integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)

# The monitor over real processes: resumption after SIGKILL, run.sqlite, swarm_watch.
find_package(SQLite3 REQUIRED)
add_executable(monitor_test harness.cpp monitor_test.cpp)
target_link_libraries(monitor_test PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 GTest::gtest_main swarm_warnings)
target_compile_definitions(monitor_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(monitor_test swarm world_server robot_agent monitor swarm_watch)
gtest_discover_tests(monitor_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 400)

# swarm_report.py on real run folders; skipped (exit 77) without python3-matplotlib.
find_program(SWARM_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SWARM_SYSTEM_PYTHON3 python3)
if(SWARM_SYSTEM_PYTHON3)
  add_test(NAME report_test
           COMMAND ${SWARM_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py
                   --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   --report ${PROJECT_SOURCE_DIR}/deploy/report/swarm_report.py
                   --tmp ${CMAKE_BINARY_DIR}/test-runs/report)
  set_tests_properties(report_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

# swarm export and record_mcap over a real run, read back with @mcap/core (deploy/export/node_modules,
# from deploy/install_deps.sh).
find_program(SWARM_NODE node)
if(SWARM_NODE)
  add_test(NAME mcap_export_test
           COMMAND ${SWARM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mcap_test.js
                   --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   --export-dir ${PROJECT_SOURCE_DIR}/deploy/export
                   --tmp ${CMAKE_BINARY_DIR}/test-runs/mcap)
  set_tests_properties(mcap_export_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)
endif()
# deploy/python/swarm_data.py (pandas) on real run folders; skipped (exit 77) without python3-pandas.
if(SWARM_SYSTEM_PYTHON3)
  add_test(NAME pandas_data_test
           COMMAND ${SWARM_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/swarm_data_test.py
                   --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   --module ${PROJECT_SOURCE_DIR}/deploy/python
                   --tmp ${CMAKE_BINARY_DIR}/test-runs/pandas)
  set_tests_properties(pandas_data_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300 SKIP_RETURN_CODE 77)
  # collect() over a real 3 x 3 swarm sweep: unique run_ids, the varied key as a column, counted samples.
  add_test(NAME sweep_table_test
           COMMAND ${SWARM_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_table_test.py
                   --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   --module ${PROJECT_SOURCE_DIR}/deploy/python
                   --tmp ${CMAKE_BINARY_DIR}/test-runs/sweep_table)
  set_tests_properties(sweep_table_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

# The algorithm family over real processes (taxis, localisation, axis).
add_executable(algorithms_integration_test harness.cpp algorithms_test.cpp)
target_link_libraries(algorithms_integration_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main swarm_warnings)
target_compile_definitions(algorithms_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs"
  SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
add_dependencies(algorithms_integration_test swarm world_server robot_agent monitor)
gtest_discover_tests(algorithms_integration_test TEST_FILTER "-*Long*"
  PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)
# Thesis-length runs (minutes): ctest -L long.
gtest_discover_tests(algorithms_integration_test TEST_FILTER "*Long*"
  PROPERTIES LABELS long RUN_SERIAL TRUE TIMEOUT 900)

# swarm evolve over real swarm runs: a tiny GA, and its resumption.
add_executable(evolve_integration_test harness.cpp evolve_test.cpp)
target_link_libraries(evolve_integration_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main swarm_warnings)
target_compile_definitions(evolve_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs"
  SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
add_dependencies(evolve_integration_test swarm world_server robot_agent monitor)
gtest_discover_tests(evolve_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)

# Faults on purpose over real processes: the timeline, process faults, swarm fault.
add_executable(faults_integration_test harness.cpp faults_test.cpp)
target_link_libraries(faults_integration_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main swarm_warnings)
target_compile_definitions(faults_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(faults_integration_test swarm world_server robot_agent monitor)
gtest_discover_tests(faults_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)

# The floor (tests/bench/floor.cpp): its records equal real lockstep runs' byte for byte.
add_executable(floor_integration_test harness.cpp floor_test.cpp)
target_link_libraries(floor_integration_test PRIVATE GTest::gtest_main swarm_warnings)
target_compile_definitions(floor_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs"
  SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
add_dependencies(floor_integration_test swarm world_server robot_agent monitor swarm_floor)
gtest_discover_tests(floor_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)
# DDS Security over real processes: secured = unsecured records; intruders change nothing.
add_executable(security_integration_test harness.cpp security_test.cpp)
find_package(OpenSSL REQUIRED)
target_link_libraries(security_integration_test PRIVATE swarm_launcher_core OpenSSL::Crypto nlohmann_json::nlohmann_json GTest::gtest_main swarm_warnings)
target_compile_definitions(security_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(security_integration_test swarm world_server robot_agent monitor intruder)
gtest_discover_tests(security_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)
# Isolation and supervision over real processes: run folders held by their
# launcher, agents dead or hung at start-up, after a restart or in the lockstep
# barrier, eight runs at once.
add_executable(isolation_integration_test harness.cpp isolation_test.cpp)
target_link_libraries(isolation_integration_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main swarm_warnings)
target_compile_definitions(isolation_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(isolation_integration_test swarm world_server robot_agent monitor)
gtest_discover_tests(isolation_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 400)
# Pinned behaviour: every shipped scenario's metrics.csv and poses.csv digests at seed 3, 20,000 steps.
find_package(OpenSSL REQUIRED)
add_executable(golden_integration_test harness.cpp golden_test.cpp)
target_link_libraries(golden_integration_test PRIVATE OpenSSL::Crypto GTest::gtest_main swarm_warnings)
target_compile_definitions(golden_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs"
  SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
add_dependencies(golden_integration_test swarm world_server robot_agent monitor)
gtest_discover_tests(golden_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)
# swarm sweep over real swarm runs: the tables against the run folders, SIGINT and --resume, bad sweep files.
add_executable(sweep_integration_test harness.cpp sweep_test.cpp)
target_link_libraries(sweep_integration_test PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 GTest::gtest_main swarm_warnings)
target_compile_definitions(sweep_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(sweep_integration_test swarm world_server robot_agent monitor swarm_floor)
gtest_discover_tests(sweep_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 600)

# Your own robot program (robot_agent/sdk, agent_command) over real processes:
# the example controller supervised, faulted and reproducible like robot_agent.
add_executable(sdk_integration_test harness.cpp sdk_test.cpp)
target_link_libraries(sdk_integration_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main swarm_warnings)
target_compile_definitions(sdk_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(sdk_integration_test swarm world_server robot_agent monitor neighbour_keeper)
gtest_discover_tests(sdk_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)

# Every binary's --version, --help and one-line bad arguments (README "Exit codes").
add_executable(cli_test harness.cpp cli_test.cpp)
target_link_libraries(cli_test PRIVATE swarm_common GTest::gtest_main swarm_warnings)
target_compile_definitions(cli_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(cli_test swarm world_server robot_agent monitor swarm_watch swarm_floor neighbour_keeper)
gtest_discover_tests(cli_test PROPERTIES LABELS integration TIMEOUT 120)

# The rules of swarm_report.py's pictures (bands within range, refusal of mixed scenarios, no beacon no taxis) and --movie.
if(SWARM_SYSTEM_PYTHON3)
  add_test(NAME report_rules_test
           COMMAND ${SWARM_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/report_rules_test.py
                   --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   --report ${PROJECT_SOURCE_DIR}/deploy/report/swarm_report.py
                   --tmp ${CMAKE_BINARY_DIR}/test-runs/report_rules)
  set_tests_properties(report_rules_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 900 SKIP_RETURN_CODE 77)
  # Every figure of swarm_report.py, sweep_report.py and the record's figures.py: one size, ticks at the
  # swept values, words, no overlapping labels, axes fitted to the data.
  add_test(NAME figure_rules_test
           COMMAND ${SWARM_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/figure_rules_test.py
                   --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR}
                   --tmp ${CMAKE_BINARY_DIR}/test-runs/figure_rules)
  set_tests_properties(figure_rules_test PROPERTIES LABELS integration TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

# swarm view in a real browser (Debian's chromium, puppeteer-core from npm in
# deploy/view/test/node_modules, installed by deploy/install_deps.sh); skipped (77) without them.
find_program(SWARM_NODE node)
if(SWARM_NODE)
  add_test(NAME view_browser_test
           COMMAND ${SWARM_NODE} ${PROJECT_SOURCE_DIR}/deploy/view/test/view_test.js
                   --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --tmp ${CMAKE_BINARY_DIR}/test-runs/view)
  set_tests_properties(view_browser_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

# The SDK as an installed package: robot_agent/examples copied out of the tree and built
# there against `cmake --install --component sdk` (find_package(swarm), and pkg-config).
add_test(NAME sdk_package_test
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sdk_package_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/test-runs/sdk_package)
set_tests_properties(sdk_package_test PROPERTIES LABELS integration TIMEOUT 900)
# Two users on one host (a second, unused uid through setpriv): domain locks of one's own; planted lock folders refused.
add_executable(users_integration_test harness.cpp users_test.cpp)
target_link_libraries(users_integration_test PRIVATE swarm_launcher_core nlohmann_json::nlohmann_json GTest::gtest_main swarm_warnings)
target_compile_definitions(users_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(users_integration_test swarm world_server robot_agent monitor)
gtest_discover_tests(users_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)

# The agents' fork server (deploy/process/fork_server.hpp) over real processes:
# forked and exec'd agents' records byte-identical, robots' own PIDs and
# surroundings, one-line errors.
add_executable(fork_server_integration_test harness.cpp fork_server_test.cpp)
target_link_libraries(fork_server_integration_test PRIVATE swarm_process nlohmann_json::nlohmann_json GTest::gtest_main swarm_warnings)
target_compile_definitions(fork_server_integration_test PRIVATE
  SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs")
add_dependencies(fork_server_integration_test swarm world_server robot_agent monitor neighbour_keeper)
gtest_discover_tests(fork_server_integration_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)
