# Cross-check of concentric_noise.yaml's in-process runs: seed 1 of noise.level [0.1], noise.ir [0.1],
# run again as real multi-process runs (`swarm sweep checks/concentric_noise.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with concentric_noise.yaml's run of the same scenario
# (record.py collect; data/concentric_noise/check.csv). The cells are concentric_noise.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as concentric_noise.yaml.
title: concentric segregation, two groups, against noise (n = 60, betas 7 and 1)
base: ../../scenarios/concentric.yaml
set:
  robots: 60
  group_betas: [7, 1]
  cadence: 100
  sample_interval: 5000
zip:
  noise.level: [0.1]
  noise.ir: [0.1]
seeds: [1]
steps: 500000
measures: [group0_distance, group1_distance, swarm_distance]
windows: {connected: final, group0_distance: 'last:10', group1_distance: 'last:10', swarm_distance: 'last:10'}
quick:
  seeds: [1]
  steps: 3000
