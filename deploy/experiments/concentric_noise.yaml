# Thesis figure 6.10 (ch. 6.1.3): "the influence of noise on the segregation
# performance is limited" (two groups, n = 60; high variability because only
# runs ending connected count). Groups at betas 7 and 1 (the widest
# difference of concentric.yaml), noise on every source together at 0, 5 and
# 10 % (2 % is concentric.yaml's cell), 500,000 steps, 5 runs (as the thesis).
title: "concentric segregation, two groups, against noise (n = 60, betas 7 and 1)"
base: ../scenarios/concentric.yaml
set: {robots: 60, group_betas: [7, 1], cadence: 100, sample_interval: 5000}
zip:
  noise.level: [0, 0.05, 0.1]
  noise.ir: [0, 0.05, 0.1]
seeds: 1-5
steps: 500000
measures: [group0_distance, group1_distance, swarm_distance]
windows:
  connected: final
  group0_distance: last:10
  group1_distance: last:10
  swarm_distance: last:10
quick: {seeds: [1], steps: 3000}
