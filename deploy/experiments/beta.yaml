# Thesis figures 4.16, 4.18 and 4.19 (ch. 4.3.2): edge connectivity rises
# sharply with beta and levels off between 5 and 10, with little dependence
# on swarm size (4.16); beta = 1 is not enough for coherence, beta >= 2 keeps
# most runs connected (4.18); odometry shares against beta and size (4.19).
# Thesis values (table 4.15): cadence 100, noise 2 %, 100,000 steps, 10 runs
# per point. The thesis's exact sizes are not legible in our copy of its
# figures; we take 10 to 60 (the thesis spans 7 to 100).
title: "beta-algorithm: connectivity and success against beta and swarm size"
base: ../scenarios/default.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 1000}
vary:
  beta: [1, 2, 3, 5, 7, 10]
  robots: [10, 20, 40, 60]
seeds: 1-10
steps: 100000
mode: lockstep
measures: [edge_connectivity, vertex_connectivity, area_per_robot]
quick: {seeds: [1], steps: 3000}
