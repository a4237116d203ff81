# Cross-check of axis.yaml's in-process runs: seed 1 of speed_ratio [-20, 0, 20],
# run again as real multi-process runs (`swarm sweep checks/axis.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with axis.yaml's run of the same scenario
# (record.py collect; data/axis/check.csv). The cells are axis.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as axis.yaml.
title: 'axis formation: axial ratio against speed ratio (N = 20)'
base: ../../scenarios/axis.yaml
set:
  robots: 20
  beta: 2
  cadence: 100
  noise: {level: 0.02}
  sample_interval: 5000
vary:
  speed_ratio: [-20, 0, 20]
seeds: [1]
steps: 500000
measures: [axial_ratio, edge_connectivity, area_per_robot]
windows: {connected: final, axial_ratio: second_half, edge_connectivity: whole, area_per_robot: whole, forward: whole,
  turn: whole}
quick:
  seeds: [1]
  steps: 3000
