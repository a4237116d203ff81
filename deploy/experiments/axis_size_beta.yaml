# Thesis figures 6.25-6.31 (ch. 6.2.3, "swarm size and beta threshold
# variation"), speed ratio -10 and 10: "clearly a separation is observable
# between the behaviours with different speed ratios" (axial ratio, 6.25), "a
# drop in performance with increasing swarm size and increasing beta"; edge
# connectivity rises with beta (6.26, 6.27) and, for ratio 10, drops with
# size, with fewer finished runs (6.28); "the normalised area is very
# similar for both values", with no decrease for increasing beta (6.31).
# Reduced grid: sizes 10, 20, 40 and beta 1, 2, 3 (the thesis's
# sizes and betas are not legible in the text), 5 runs per point (as
# the thesis), 500,000 steps, noise 2 %.
title: "axis formation: speed ratio -10 and 10 against swarm size and beta"
base: ../scenarios/axis.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  speed_ratio: [-10, 10]
  beta: [1, 2, 3]
  robots: [10, 20, 40]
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
