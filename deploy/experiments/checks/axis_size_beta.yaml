# Cross-check of axis_size_beta.yaml's in-process runs: seed 1 of speed_ratio [-10, 10], beta [1, 2, 3], robots [10],
# run again as real multi-process runs (`swarm sweep checks/axis_size_beta.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with axis_size_beta.yaml's run of the same scenario
# (record.py collect; data/axis_size_beta/check.csv). The cells are axis_size_beta.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as axis_size_beta.yaml.
title: 'axis formation: speed ratio -10 and 10 against swarm size and beta'
base: ../../scenarios/axis.yaml
set:
  cadence: 100
  noise: {level: 0.02}
  sample_interval: 5000
vary:
  speed_ratio: [-10, 10]
  beta: [1, 2, 3]
  robots: [10]
seeds: [1]
steps: 500000
measures: [axial_ratio, edge_connectivity, area_per_robot]
windows: {connected: final, axial_ratio: second_half, edge_connectivity: whole, area_per_robot: whole, forward: whole,
  turn: whole}
quick:
  seeds: [1]
  steps: 3000
