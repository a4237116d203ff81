# Thesis figures 6.11 to 6.13 (ch. 6.1.3): three groups (id mod 3) at betas
# 7, b and 1, b from 2 to 5: the group with the intermediate beta ends at a
# mean distance to the centroid between the other two. 60 robots (6.12 over
# sizes, 6.13 at 20), noise 2 %, 500,000 steps, 5 runs per point.
title: "concentric segregation, three groups: distance to the centroid against the middle beta"
base: ../scenarios/concentric.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  group_betas: [[7, 2, 1], [7, 3, 1], [7, 4, 1], [7, 5, 1]]
  robots: [20, 60]
seeds: 1-5
steps: 500000
measures: [group0_distance, group1_distance, group2_distance, swarm_distance]
quick: {seeds: [1], steps: 3000}
