# Thesis figures 4.62, 4.63 (ch. 4.5.3): "the proposed approach is globally
# resilient to noise": the insiders stay nearer the centroid than the
# outsiders as noise rises on every source together (radio, IR, actuators,
# light), although "connection noise has a direct impact on the degree
# values". 20 robots, beta 2, cadence 100, 100,000 steps, 10 runs per point.
title: "localisation against noise (n = 20, beta = 2)"
base: ../scenarios/localisation.yaml
set: {robots: 20, beta: 2, cadence: 100, sample_interval: 1000}
zip:
  noise.level: [0, 0.02, 0.05, 0.1]
  noise.ir: [0, 0.02, 0.05, 0.1]
seeds: 1-10
steps: 100000
measures: [insider_distance, outsider_distance, swarm_distance]
windows:
  connected: final
  insider_distance: whole
  outsider_distance: whole
  swarm_distance: whole
  insider_share: whole
  outsider_share: whole
quick: {seeds: [1], steps: 3000}
