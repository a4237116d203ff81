# Thesis figures 6.8 and 6.9 (ch. 6.1.3): two groups, a third of the robots
# at beta 7 and two thirds at beta 1 to 5: the high-beta group ends nearer
# the centroid, a difference that levels down as the betas get closer (6.8,
# 60 robots), over swarm sizes (6.9). Thesis values (table 6.7): noise 2 %,
# 500,000 steps, 5 runs per point, successful runs only.
title: "concentric segregation, two groups: distance to the centroid against the lower beta"
base: ../scenarios/concentric.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  group_betas: [[7, 1], [7, 2], [7, 3], [7, 4], [7, 5]]
  robots: [20, 60]
seeds: 1-5
steps: 500000
measures: [group0_distance, group1_distance, swarm_distance]
quick: {seeds: [1], steps: 3000}
