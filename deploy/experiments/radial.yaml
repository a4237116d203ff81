# Thesis figures 6.15 to 6.18 (ch. 6.1.4): radial segregation, beta by the
# lost robot's group (own group 7, preferred group b = 2 to 5, other 1). In
# topology B (a chain 0-1-2, group 1 preferred by both others) groups 0 and 2
# end farther apart than 0-1 or 1-2 (6.18); topology A (each group prefers
# the next) for comparison (6.15-6.17). 60 robots, noise 2 %, 500,000 steps,
# 5 runs per point.
title: "radial segregation: mean minimum distances between groups against the preferred beta"
base: ../scenarios/radial_b.yaml
set: {robots: 60, cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  radial_betas: [[7, 2, 1], [7, 3, 1], [7, 4, 1], [7, 5, 1]]
  radial_preset: [topology_b, topology_a]
seeds: 1-5
steps: 500000
measures: [mindist_0_1, mindist_1_2, mindist_0_2, mindist_2_0]
quick: {seeds: [1], steps: 3000}
