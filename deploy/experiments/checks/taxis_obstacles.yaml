# Cross-check of taxis_obstacles.yaml's in-process runs: seed 1 of beta [2], robots [7],
# run again as real multi-process runs (`swarm sweep checks/taxis_obstacles.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with taxis_obstacles.yaml's run of the same scenario
# (record.py collect; data/taxis_obstacles/check.csv). The cells are taxis_obstacles.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as taxis_obstacles.yaml.
title: 'taxis through obstacles: progress and successful runs against beta and swarm size'
base: ../../scenarios/taxis_gaps.yaml
set:
  cadence: 100
  noise: {level: 0.02}
  sample_interval: 10000
vary:
  beta: [2]
  robots: [7]
seeds: [1]
steps: 1000000
measures: [progress, beacon_distance, edge_connectivity]
windows: {connected: final, progress: final, edge_connectivity: whole, forward: whole, turn: whole}
quick:
  seeds: [1]
  steps: 3000
