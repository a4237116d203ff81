# Thesis figures 4.5, 4.6 and 4.7 (ch. 4.2): with the alpha-algorithm,
# connectivity drops from 20 to 60 robots (4.5), a higher alpha packs the
# swarm closer (less area per robot, 4.6), and the share of runs that finish
# connected varies a lot with alpha, apparently independently of swarm size
# (4.7). Thesis values (table 4.4): 20 or 60 robots, noise 2 %, 50,000 steps,
# 10 runs per point, measures of successful runs. The alpha values of its
# figures are not legible in our copy; we take 2 to 12 around its default 6.
title: "alpha-algorithm: connectivity and finished runs against alpha and swarm size"
base: ../scenarios/alpha.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 1000}
vary:
  alpha: [2, 4, 6, 8, 10, 12]
  robots: [20, 60]
seeds: 1-10
steps: 50000
measures: [edge_connectivity, vertex_connectivity, area_per_robot]
quick: {seeds: [1], steps: 3000}
windows:
  connected: final
  edge_connectivity: whole
  vertex_connectivity: whole
  forward: whole
  turn: whole
  area_per_robot: whole
