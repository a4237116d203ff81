# Cross-check of concentric3.yaml's in-process runs: seed 1 of group_betas [[7, 3, 1]], robots [20],
# run again as real multi-process runs (`swarm sweep checks/concentric3.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with concentric3.yaml's run of the same scenario
# (record.py collect; data/concentric3/check.csv). The cells are concentric3.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as concentric3.yaml.
title: 'concentric segregation, three groups: distance to the centroid against the middle beta'
base: ../../scenarios/concentric.yaml
set:
  cadence: 100
  noise: {level: 0.02}
  sample_interval: 5000
vary:
  group_betas:
  - [7, 3, 1]
  robots: [20]
seeds: [1]
steps: 500000
measures: [group0_distance, group1_distance, group2_distance, swarm_distance]
windows: {connected: final, group0_distance: 'last:10', group1_distance: 'last:10', group2_distance: 'last:10',
  swarm_distance: 'last:10'}
quick:
  seeds: [1]
  steps: 3000
