# Cross-check of axis_noise.yaml's in-process runs: seed 1 of speed_ratio [-10, 10], noise.level [0.1], noise.ir [0.1],
# run again as real multi-process runs (`swarm sweep checks/axis_noise.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with axis_noise.yaml's run of the same scenario
# (record.py collect; data/axis_noise/check.csv). The cells are axis_noise.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as axis_noise.yaml.
title: axis formation against noise (N = 20, speed ratio -10 and 10)
base: ../../scenarios/axis.yaml
set: {robots: 20, beta: 2, cadence: 100, sample_interval: 5000}
vary:
  speed_ratio: [-10, 10]
zip:
  noise.level: [0.1]
  noise.ir: [0.1]
seeds: [1]
steps: 500000
measures: [axial_ratio, edge_connectivity]
windows: {connected: final, axial_ratio: second_half, edge_connectivity: whole, forward: whole, turn: whole}
quick:
  seeds: [1]
  steps: 3000
