# Cross-check of radial_size.yaml's in-process runs: seed 1 of radial_preset [topology_b, topology_a], robots [20],
# run again as real multi-process runs (`swarm sweep checks/radial_size.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with radial_size.yaml's run of the same scenario
# (record.py collect; data/radial_size/check.csv). The cells are radial_size.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as radial_size.yaml.
title: radial segregation over swarm sizes (preferred beta 3)
base: ../../scenarios/radial_b.yaml
set:
  radial_betas: [7, 3, 1]
  cadence: 100
  noise: {level: 0.02}
  sample_interval: 5000
vary:
  radial_preset: [topology_b, topology_a]
  robots: [20]
seeds: [1]
steps: 500000
measures: [mindist_0_1, mindist_1_2, mindist_0_2]
windows:
  connected: final
  mindist_0_1: ['last:10', 'over_first:10']
  mindist_1_2: ['last:10', 'over_first:10']
  mindist_0_2: ['last:10', 'over_first:10']
  mindist_1_0: ['last:10', 'over_first:10']
  mindist_2_1: ['last:10', 'over_first:10']
  mindist_2_0: ['last:10', 'over_first:10']
quick:
  seeds: [1]
  steps: 3000
