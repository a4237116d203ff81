# Cross-check of taxis_noise.yaml's in-process runs: seed 1 of label [radio_2], noise.level [0.05], noise.ir [0.05], noise.message_loss [0.02],
# run again as real multi-process runs (`swarm sweep checks/taxis_noise.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with taxis_noise.yaml's run of the same scenario
# (record.py collect; data/taxis_noise/check.csv). The cells are taxis_noise.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as taxis_noise.yaml.
title: 'taxis against noise: every source together, and with message loss fixed at 2 %'
base: ../../scenarios/taxis.yaml
set: {robots: 20, beta: 2, cadence: 100, sample_interval: 10000}
zip:
  label: [radio_2]
  noise.level: [0.05]
  noise.ir: [0.05]
  noise.message_loss: [0.02]
seeds: [1]
steps: 1000000
measures: [progress, edge_connectivity]
windows: {connected: final, progress: final, edge_connectivity: whole, forward: whole, turn: whole}
quick:
  seeds: [1]
  steps: 3000
