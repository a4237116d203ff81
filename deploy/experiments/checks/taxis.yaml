# Cross-check of taxis.yaml's in-process runs: seed 1 of beta [1, 2, 3], robots [7],
# run again as real multi-process runs (`swarm sweep checks/taxis.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with taxis.yaml's run of the same scenario
# (record.py collect; data/taxis/check.csv). The cells are taxis.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as taxis.yaml.
title: 'taxis: progress toward the beacon and successful runs against beta and swarm size'
base: ../../scenarios/taxis.yaml
set:
  cadence: 100
  noise: {level: 0.02}
  sample_interval: 10000
vary:
  beta: [1, 2, 3]
  robots: [7]
seeds: [1]
steps: 1000000
measures: [progress, beacon_distance, edge_connectivity]
windows: {connected: final, progress: final, edge_connectivity: whole, forward: whole, turn: whole}
quick:
  seeds: [1]
  steps: 3000
