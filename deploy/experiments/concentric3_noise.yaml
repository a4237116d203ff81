# Thesis figure 6.13 (ch. 6.1.3, n = 20): "3-group segregation seems to be
# more sensitive to noise with increasing variability among the runs. But on
# the average the general character is conserved": the order group 0 (beta
# 7) nearest, group 1 (beta 3) between, group 2 (beta 1) farthest. Noise on
# every source together at 0, 5, 10 % (2 %: concentric3.yaml), 500,000
# steps, 5 runs.
title: "concentric segregation, three groups, against noise (n = 20, betas 7, 3, 1)"
base: ../scenarios/concentric.yaml
set: {robots: 20, group_betas: [7, 3, 1], cadence: 100, sample_interval: 5000}
zip:
  noise.level: [0, 0.05, 0.1]
  noise.ir: [0, 0.05, 0.1]
seeds: 1-5
steps: 500000
measures: [group0_distance, group1_distance, group2_distance]
windows:
  connected: final
  group0_distance: last:10
  group1_distance: last:10
  group2_distance: last:10
  swarm_distance: last:10
quick: {seeds: [1], steps: 3000}
