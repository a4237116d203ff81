include(GoogleTest)
# Each area has its own folder of unit tests.
foreach(area monitor world agent scenario evolve launcher sweep placement)
  add_subdirectory(unit/${area})
endforeach()
add_subdirectory(integration)
# A swarm spread over several hosts: launcher units, swarm agents, the netns harness.
add_subdirectory(distributed)
# A real Slurm cluster in namespaces: swarm sweep --slurm, swarm run --slurm.
add_subdirectory(slurm)
add_subdirectory(bench)

# Every unit test executable (no processes, no DDS), for the sanitizer build in
# CI: cmake --build --preset asan-ubsan --target unit_tests
add_custom_target(unit_tests)
add_dependencies(unit_tests
  agent_controller_test
  agent_algorithms_test
  monitor_core_test
  scenario_test
  scenario_algorithms_test
  evolve_test
  scenario_faults_test
  yaml_input_test
  world_medium_test
  world_core_test
  world_faults_test
  world_stepper_test
  world_noise_readings_test
  launcher_supervisor_test
  fork_request_test
  vouch_test
  view_host_test
  progress_test
  suggest_test
  sweep_core_test
  sweep_slurm_core_test
  placement_slurm_test
  hosts_test
  agent_sdk_test
  agent_readings_test
  scenario_keys_test
  text_file_test
  run_folder_test
)
add_dependencies(unit_tests provenance_test evolve_example_test)  # provenance; deploy/EVOLVE.yaml

# The readings search's analysis (deploy/experiments/readings/analyse.py): success
# definitions, Fisher's test, and the committed record's tables against its runs.csv.
find_program(SWARM_ANALYSE_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SWARM_ANALYSE_PYTHON3 python3)
if(SWARM_ANALYSE_PYTHON3)
  add_test(NAME readings_record_test COMMAND ${SWARM_ANALYSE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/experiments/analyse_test.py)
  set_tests_properties(readings_record_test PROPERTIES LABELS record TIMEOUT 60)
  # The reproduction record (deploy/experiments/record.py): its statistics, the claims'
  # rules, the sweep files' grids against the thesis's (--dry-run), and README.md's
  # generated sections against the committed data/*/runs.csv.
  add_test(NAME experiments_record_test
           COMMAND ${SWARM_ANALYSE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/experiments/record_test.py $<TARGET_FILE:swarm>)
  set_tests_properties(experiments_record_test PROPERTIES LABELS record TIMEOUT 120)
endif()

# The walls between folders: every #include allowed by the table of
# .ci/check_includes.py (which folder may include which; a core never an edge,
# a process never another's folder), and a planted crossing it must catch.
add_test(NAME include_walls_test COMMAND python3 ${PROJECT_SOURCE_DIR}/.ci/check_includes.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME include_walls_self_test COMMAND python3 ${PROJECT_SOURCE_DIR}/.ci/check_includes.py --self-test)
set_tests_properties(include_walls_test include_walls_self_test PROPERTIES TIMEOUT 60)
