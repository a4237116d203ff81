# Cross-check of localisation_noise.yaml's in-process runs: seed 1 of every cell,
# run again as real multi-process runs (`swarm sweep checks/localisation_noise.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with localisation_noise.yaml's run of the same scenario
# (record.py collect; data/localisation_noise/check.csv). The cells are localisation_noise.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as localisation_noise.yaml.
title: localisation against noise (n = 20, beta = 2)
base: ../../scenarios/localisation.yaml
set: {robots: 20, beta: 2, cadence: 100, sample_interval: 1000}
zip:
  noise.level: [0, 0.02, 0.05, 0.1]
  noise.ir: [0, 0.02, 0.05, 0.1]
seeds: [1]
steps: 100000
measures: [insider_distance, outsider_distance, swarm_distance]
windows: {connected: final, insider_distance: whole, outsider_distance: whole, swarm_distance: whole, insider_share: whole,
  outsider_share: whole}
quick:
  seeds: [1]
  steps: 3000
