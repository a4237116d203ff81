# Cross-check of real_robots_turn.yaml's in-process runs: seed 1 of every cell,
# run again as real multi-process runs (`swarm sweep checks/real_robots_turn.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with real_robots_turn.yaml's run of the same scenario
# (record.py collect; data/real_robots_turn/check.csv). The cells are real_robots_turn.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as real_robots_turn.yaml.
title: 'emulated real robots: the first split against the turning speed'
base: ../../scenarios/default.yaml
set:
  robots: 7
  beta: 2
  cadence: 100
  ir_range: 16
  noise: {level: 0.1}
  sample_interval: 1000
vary:
  turn_rate: [4.2, 2.1, 1.4, 1.05]
seeds: [1]
steps: 100000
measures: [edge_connectivity, forward, turn]
windows: {connected: final, edge_connectivity: whole, forward: whole, turn: whole}
quick:
  seeds: [1]
  steps: 3000
