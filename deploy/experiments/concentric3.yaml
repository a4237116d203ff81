# Thesis figures 6.11 and 6.12 (ch. 6.1.3): three groups (id mod 3) at betas
# 7, b and 1, b from 2 to 5: "the group with an intermediate beta value
# presents a mean distance to the center of mass inbetween the groups with
# maximal and minimal beta value"; "the difference between the intermediate
# and the maximal value group levels down" as b rises (6.11, n = 20); the
# order "is independent of swarm size" (6.12). Table 6.7: size 20 or 60,
# noise 2 %, 500,000 steps, 5 runs, connected runs only; the mean of the last
# 10 samples.
title: "concentric segregation, three groups: distance to the centroid against the middle beta"
base: ../scenarios/concentric.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  group_betas: [[7, 2, 1], [7, 3, 1], [7, 4, 1], [7, 5, 1]]
  robots: [20, 60]
seeds: 1-5
steps: 500000
measures: [group0_distance, group1_distance, group2_distance, swarm_distance]
windows:
  connected: final
  group0_distance: last:10
  group1_distance: last:10
  group2_distance: last:10
  swarm_distance: last:10
quick: {seeds: [1], steps: 3000}
