# Thesis figures 6.8 and 6.9 (ch. 6.1.3): two groups, a third of the robots
# (group 0) at beta 7 and the rest (group 1) at beta 1 to 5: "a clear
# difference in the distances [to the centre of mass] is visible, which
# levels down as the difference between the beta values diminishes" (6.8, n =
# 60); the difference "is observable over the whole parameter space" (6.9,
# over sizes). Thesis values (table 6.7): size 20 or 60, cadence 100, noise 2
# %, 500,000 steps, 5 runs; only runs that finish connected count. The
# segregation measure is the mean of the last 10 samples (`last:10`).
title: "concentric segregation, two groups: distance to the centroid against the lower beta"
base: ../scenarios/concentric.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  group_betas: [[7, 1], [7, 2], [7, 3], [7, 4], [7, 5]]
  robots: [20, 60]
seeds: 1-5
steps: 500000
measures: [group0_distance, group1_distance, swarm_distance]
windows:
  connected: final
  group0_distance: last:10
  group1_distance: last:10
  swarm_distance: last:10
quick: {seeds: [1], steps: 3000}
