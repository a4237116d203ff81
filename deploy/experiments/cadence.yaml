# Thesis figures 4.23 and 4.24 (ch. 4.3.2): connectivity rises with the
# cadence up to about 150 steps and drops at 200 (a U-turn takes 180 steps,
# so a robot still turning ignores the next decision), for every beta (4.23);
# forward time grows with the cadence, then levels (4.24). 20 robots, noise
# 2 %, 100,000 steps, 10 runs per point. The coherence constant stays 10
# cadences (coherence_cadences), as in the thesis's definition (ch. 3.5.1).
title: "beta-algorithm: connectivity and odometry against cadence (n = 20)"
base: ../scenarios/default.yaml
set: {robots: 20, noise: {level: 0.02}, sample_interval: 1000}
vary:
  cadence: [50, 100, 150, 200, 250, 300]
  beta: [2, 5]
seeds: 1-10
steps: 100000
measures: [edge_connectivity, vertex_connectivity]
quick: {seeds: [1], steps: 3000}
windows:
  connected: final
  edge_connectivity: whole
  vertex_connectivity: whole
  forward: whole
  turn: whole
  area_per_robot: whole
