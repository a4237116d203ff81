# Thesis figures 6.32-6.35 (ch. 6.2.3, "speed ratio"): the axial ratio "stays
# at a relatively high ratio value for negative values and sharply decreases
# to reach the state of the swarm for positive values", the neutral ratio 0
# between (6.32: "a remarkable instance of phase transition", N = 20 and 60,
# ratios -20 to 20 on its axis); edge connectivity "stays relatively constant
# for negative speed ratio values", and for positive values "the smaller swarm
# (N = 20) has increasing connectivity" (6.33); successful runs (6.34);
# odometry (6.35). This file: N = 20 at every ratio of the axis;
# axis60.yaml: N = 60. Table 6.24: beta 2, cadence 100, noise 2 %, 500,000
# steps, 5 runs; values of successful runs; the shape measure over the
# second half of the run (`second_half`).
title: "axis formation: axial ratio against speed ratio (N = 20)"
base: ../scenarios/axis.yaml
set: {robots: 20, beta: 2, cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  speed_ratio: [-20, -10, -5, -2, 0, 2, 5, 10, 20]
seeds: 1-5
steps: 500000
measures: [axial_ratio, edge_connectivity, area_per_robot]
windows:
  connected: final
  axial_ratio: second_half
  edge_connectivity: whole
  area_per_robot: whole
  forward: whole
  turn: whole
quick: {seeds: [1], steps: 3000}
