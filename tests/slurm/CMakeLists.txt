# A real Slurm cluster on this machine (cluster.sh: munged, slurmctld and a
# slurmd per node from Debian's slurm-wlm and munge, each node in network, UTS
# and mount namespaces of its own). Root only: skipped (77) elsewhere, and
# where the packages or namespaces are missing.
add_test(NAME slurm_sweep_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_BINARY_DIR}/test-runs/slurm-sweep)
set_tests_properties(slurm_sweep_test PROPERTIES
  LABELS "integration;slurm;netns" RUN_SERIAL TRUE TIMEOUT 600 SKIP_RETURN_CODE 77)
add_test(NAME slurm_run_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_slurm_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_BINARY_DIR}/test-runs/slurm-run)
set_tests_properties(slurm_run_test PROPERTIES
  LABELS "integration;slurm;netns" RUN_SERIAL TRUE TIMEOUT 600 SKIP_RETURN_CODE 77)
