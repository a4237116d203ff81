# Cross-check of area_estimators.yaml's in-process runs: seed 1 of beta [1, 2, 3, 5, 10], robots [7],
# run again as real multi-process runs (`swarm sweep checks/area_estimators.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with area_estimators.yaml's run of the same scenario
# (record.py collect; data/area_estimators/check.csv). The cells are area_estimators.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as area_estimators.yaml.
title: area and its two estimators against swarm size and beta
base: ../../scenarios/default.yaml
set:
  cadence: 100
  noise: {level: 0.02}
  sample_interval: 1000
vary:
  beta: [1, 2, 3, 5, 10]
  robots: [7]
seeds: [1]
steps: 100000
measures: [area, area_packed, area_upper]
windows: {connected: final, area: whole, area_packed: whole, area_upper: whole, area_per_robot: whole}
quick:
  seeds: [1]
  steps: 3000
