# Cross-check of radial_noise.yaml's in-process runs: seed 1 of radial_preset [topology_a], noise.level [0.1], noise.ir [0.1],
# run again as real multi-process runs (`swarm sweep checks/radial_noise.yaml --engine inprocess`:
# each in-process run and its multi-process twin, metrics.csv and poses.csv compared byte
# for byte) and each in-process run compared with radial_noise.yaml's run of the same scenario
# (record.py collect; data/radial_noise/check.csv). The cells are radial_noise.yaml's cheapest that
# still cover its algorithm and each varied key; the rest as radial_noise.yaml.
title: radial segregation against noise (n = 60, preferred beta 3)
base: ../../scenarios/radial_b.yaml
set:
  robots: 60
  radial_betas: [7, 3, 1]
  cadence: 100
  sample_interval: 5000
vary:
  radial_preset: [topology_a]
zip:
  noise.level: [0.1]
  noise.ir: [0.1]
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
