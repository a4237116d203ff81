# Thesis figures 6.36-6.39 (ch. 6.2.3, "noise"), "a parallel increase in the
# noise level is used": a decrease of performance "with a leveling of the
# qualitative difference between positive and negative speed ratio values"
# (6.36); edge connectivity "largely conserved" (6.37); "a sensible decrease"
# of successful runs (6.38); the forward share falls toward half (6.39).
# Speed ratio -10 and 10, N = 20 (the thesis also draws 60), noise on every
# source together 0-10 %, beta 2, 500,000 steps, 5 runs.
title: "axis formation against noise (N = 20, speed ratio -10 and 10)"
base: ../scenarios/axis.yaml
set: {robots: 20, beta: 2, cadence: 100, sample_interval: 5000}
vary:
  speed_ratio: [-10, 10]
zip:
  noise.level: [0, 0.02, 0.05, 0.1]
  noise.ir: [0, 0.02, 0.05, 0.1]
seeds: 1-5
steps: 500000
measures: [axial_ratio, edge_connectivity]
windows:
  connected: final
  axial_ratio: second_half
  edge_connectivity: whole
  forward: whole
  turn: whole
quick: {seeds: [1], steps: 3000}
