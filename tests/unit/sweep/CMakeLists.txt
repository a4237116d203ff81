# swarm sweep's pure core: the sweep file, the grid, results.csv and cells.csv.
add_executable(sweep_core_test sweep_test.cpp)
target_link_libraries(sweep_core_test PRIVATE swarm_sweep_core swarm_sweep GTest::gtest_main swarm_warnings)
target_compile_definitions(sweep_core_test PRIVATE SWARM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
gtest_discover_tests(sweep_core_test)

# swarm sweep --slurm's pure part: chunks, the sbatch command line, squeue, end records.
add_executable(sweep_slurm_core_test slurm_test.cpp)
target_link_libraries(sweep_slurm_core_test PRIVATE swarm_sweep_core GTest::gtest_main swarm_warnings)
gtest_discover_tests(sweep_slurm_core_test)

# Every shipped experiment parses, and each of its cells is a valid scenario
# (swarm sweep --dry-run starts nothing).
file(GLOB SWARM_EXPERIMENTS ${PROJECT_SOURCE_DIR}/deploy/experiments/*.yaml)
foreach(experiment ${SWARM_EXPERIMENTS})
  get_filename_component(name ${experiment} NAME_WE)
  add_test(NAME experiment_parses_${name} COMMAND $<TARGET_FILE:swarm> sweep ${experiment} --dry-run)
  set_tests_properties(experiment_parses_${name} PROPERTIES LABELS "sweep;integration")  # runs the swarm binary
  # Its --quick variant over real runs, and its figures: minutes, so `ctest -L long`.
  set(dir ${CMAKE_BINARY_DIR}/test-runs/experiments/${name})
  add_test(NAME experiment_quick_${name}
           COMMAND sh -c "rm -rf '${dir}' && '$<TARGET_FILE:swarm>' sweep '${experiment}' --quick --out '${dir}' && '$<TARGET_FILE:swarm>' report '${dir}'")
  set_tests_properties(experiment_quick_${name} PROPERTIES LABELS long RUN_SERIAL TRUE TIMEOUT 900)
endforeach()
