# Cross-check of concentric.yaml's in-process runs: seed 1 of group_betas [[7, 1], [7, 5]], robots [20],
# run again as real multi-process runs (`swarm sweep checks/concentric.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with concentric.yaml's run of the same scenario
# (record.py collect; data/concentric/check.csv). The cells are concentric.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as concentric.yaml.
title: 'concentric segregation, two groups: distance to the centroid against the lower beta'
base: ../../scenarios/concentric.yaml
set:
  cadence: 100
  noise: {level: 0.02}
  sample_interval: 5000
vary:
  group_betas:
  - [7, 1]
  - [7, 5]
  robots: [20]
seeds: [1]
steps: 500000
measures: [group0_distance, group1_distance, swarm_distance]
windows: {connected: final, group0_distance: 'last:10', group1_distance: 'last:10', swarm_distance: 'last:10'}
quick:
  seeds: [1]
  steps: 3000
