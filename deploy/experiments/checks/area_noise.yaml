# Cross-check of area_noise.yaml's in-process runs: seed 1 of every cell,
# run again as real multi-process runs (`swarm sweep checks/area_noise.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with area_noise.yaml's run of the same scenario
# (record.py collect; data/area_noise/check.csv). The cells are area_noise.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as area_noise.yaml.
title: area and its two estimators against noise (n = 20, beta = 2)
base: ../../scenarios/default.yaml
set: {robots: 20, beta: 2, cadence: 100, sample_interval: 1000}
zip:
  noise.level: [0, 0.02, 0.05, 0.1]
  noise.ir: [0, 0.02, 0.05, 0.1]
seeds: [1]
steps: 100000
measures: [area, area_packed, area_upper]
windows: {connected: final, area: whole, area_packed: whole, area_upper: whole}
quick:
  seeds: [1]
  steps: 3000
