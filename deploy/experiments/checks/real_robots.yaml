# Cross-check of real_robots.yaml's in-process runs: seed 1 of every cell,
# run again as real multi-process runs (`swarm sweep checks/real_robots.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with real_robots.yaml's run of the same scenario
# (record.py collect; data/real_robots/check.csv). The cells are real_robots.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as real_robots.yaml.
title: 'the real-robot chapter, emulated: run length and odometry against size, beta and cadence'
base: ../../scenarios/default.yaml
set:
  ir_range: 16
  turn_rate: 4.2
  noise: {level: 0.1}
  sample_interval: 1000
zip:
  label: [size, size, size, size, beta, beta, beta, beta, beta, beta, beta, cadence, cadence, cadence]
  robots: [2, 4, 6, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7]
  beta: [2, 2, 2, 2, 0, 1, 2, 3, 4, 5, 6, 2, 2, 2]
  cadence: [100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 50, 150, 200]
seeds: [1]
steps: 100000
measures: [edge_connectivity, forward, turn]
windows: {connected: final, edge_connectivity: whole, forward: whole, turn: whole, area_per_robot: whole}
quick:
  seeds: [1]
  steps: 3000
