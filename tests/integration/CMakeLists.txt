# One integration test program: harness.cpp (harness.hpp: run the binaries, read
# a run folder) and SOURCES, linked with LIBS, built after the run's four
# binaries and DEPENDS. Its tests are ctest cases labelled `integration`, one at
# a time (real processes over real DDS do not share the two cores well), each
# within TIMEOUT seconds; PARALLEL lets them run beside others, NO_DISCOVER
# leaves the ctest cases to the caller.
function(swarm_integration_test name)
  cmake_parse_arguments(T "PARALLEL;NO_DISCOVER" "TIMEOUT" "SOURCES;LIBS;DEPENDS" ${ARGN})
  add_executable(${name} harness.cpp ${T_SOURCES})
  target_link_libraries(${name} PRIVATE swarm_common ${T_LIBS} GTest::gtest_main swarm_warnings)
  target_compile_definitions(${name} PRIVATE
    SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    SWARM_TEST_TMP="${CMAKE_BINARY_DIR}/test-runs"
    SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
  add_dependencies(${name} swarm world_server robot_agent monitor ${T_DEPENDS})
  if(T_NO_DISCOVER)
    return()
  endif()
  if(T_PARALLEL)
    gtest_discover_tests(${name} PROPERTIES LABELS integration TIMEOUT ${T_TIMEOUT})
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT ${T_TIMEOUT})
  endif()
endfunction()

add_executable(rogue_agent rogue_agent.cpp)
target_link_libraries(rogue_agent PRIVATE swarm_dds)
add_executable(forger forger.cpp)
target_link_libraries(forger PRIVATE swarm_dds)
# DDS Security: a participant that tries what its credentials (none, or an agent's) do not allow.
add_executable(intruder intruder.cpp)
target_link_libraries(intruder PRIVATE swarm_dds)

swarm_integration_test(integration_test SOURCES run_test.cpp LIBS swarm_scenario nlohmann_json::nlohmann_json DEPENDS rogue_agent forger TIMEOUT 300)

# The monitor over real processes: resumption after SIGKILL, run.sqlite, swarm_watch.
find_package(SQLite3 REQUIRED)
swarm_integration_test(monitor_test SOURCES monitor_test.cpp LIBS nlohmann_json::nlohmann_json SQLite::SQLite3 DEPENDS swarm_watch TIMEOUT 400)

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
swarm_integration_test(algorithms_integration_test SOURCES algorithms_test.cpp LIBS nlohmann_json::nlohmann_json NO_DISCOVER)
gtest_discover_tests(algorithms_integration_test TEST_FILTER "-*Long*"
  PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 300)
# Thesis-length runs (minutes): ctest -L long.
gtest_discover_tests(algorithms_integration_test TEST_FILTER "*Long*"
  PROPERTIES LABELS long RUN_SERIAL TRUE TIMEOUT 900)

# swarm evolve over real swarm runs: a tiny GA, and its resumption.
swarm_integration_test(evolve_integration_test SOURCES evolve_test.cpp LIBS nlohmann_json::nlohmann_json TIMEOUT 300)

# Faults on purpose over real processes: the timeline, process faults, swarm fault.
swarm_integration_test(faults_integration_test SOURCES faults_test.cpp LIBS nlohmann_json::nlohmann_json TIMEOUT 300)

# The floor (tests/bench/floor.cpp): its records equal real lockstep runs' byte for byte.
swarm_integration_test(floor_integration_test SOURCES floor_test.cpp DEPENDS swarm_floor TIMEOUT 300)
# DDS Security over real processes: secured = unsecured records; intruders change nothing.
find_package(OpenSSL REQUIRED)
swarm_integration_test(security_integration_test SOURCES security_test.cpp LIBS swarm_launcher_core OpenSSL::Crypto nlohmann_json::nlohmann_json DEPENDS intruder TIMEOUT 300)
# Isolation and supervision over real processes: run folders held by their
# launcher, agents dead or hung at start-up, after a restart or in the lockstep
# barrier, eight runs at once.
swarm_integration_test(isolation_integration_test SOURCES isolation_test.cpp LIBS nlohmann_json::nlohmann_json TIMEOUT 400)
# Pinned behaviour: every shipped scenario's metrics.csv and poses.csv digests at seed 3, 20,000 steps.
find_package(OpenSSL REQUIRED)
swarm_integration_test(golden_integration_test SOURCES golden_test.cpp LIBS OpenSSL::Crypto TIMEOUT 300)
# swarm sweep over real swarm runs: the tables against the run folders, SIGINT and --resume, bad sweep files.
swarm_integration_test(sweep_integration_test SOURCES sweep_test.cpp LIBS nlohmann_json::nlohmann_json SQLite::SQLite3 DEPENDS swarm_floor TIMEOUT 600)

# Your own robot program (robot_agent/sdk, agent_command) over real processes:
# the example controller supervised, faulted and reproducible like robot_agent.
swarm_integration_test(sdk_integration_test SOURCES sdk_test.cpp LIBS nlohmann_json::nlohmann_json DEPENDS neighbour_keeper TIMEOUT 300)

# Every binary's --version, --help and one-line bad arguments (README "Exit codes").
swarm_integration_test(cli_test SOURCES cli_test.cpp LIBS swarm_common DEPENDS swarm_watch swarm_floor neighbour_keeper TIMEOUT 120 PARALLEL)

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
swarm_integration_test(users_integration_test SOURCES users_test.cpp LIBS swarm_launcher_core nlohmann_json::nlohmann_json TIMEOUT 300)

# The agents' fork server (deploy/process/fork_server.hpp) over real processes:
# forked and exec'd agents' records byte-identical, robots' own PIDs and
# surroundings, one-line errors.
swarm_integration_test(fork_server_integration_test SOURCES fork_server_test.cpp LIBS swarm_process nlohmann_json::nlohmann_json DEPENDS neighbour_keeper TIMEOUT 300)
