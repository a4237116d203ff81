# Cross-check of localisation.yaml's in-process runs: seed 1 of beta [1, 2, 3, 5, 10], robots [7],
# run again as real multi-process runs (`swarm sweep checks/localisation.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with localisation.yaml's run of the same scenario
# (record.py collect; data/localisation/check.csv). The cells are localisation.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as localisation.yaml.
title: 'localisation: insiders'' and outsiders'' distance to the centroid against swarm size and beta'
base: ../../scenarios/localisation.yaml
set:
  cadence: 100
  noise: {level: 0.02}
  sample_interval: 1000
vary:
  beta: [1, 2, 3, 5, 10]
  robots: [7]
seeds: [1]
steps: 100000
measures: [insider_distance, outsider_distance, swarm_distance, insider_share, outsider_share]
windows: {connected: final, insider_distance: whole, outsider_distance: whole, swarm_distance: whole, insider_share: whole,
  outsider_share: whole}
quick:
  seeds: [1]
  steps: 3000
