# Thesis figures 4.8 and 4.9 (ch. 4.2): at alpha = 6 the alpha-algorithm's
# connectivity falls steadily as the swarm grows (4.8), and the area per
# robot decreases slightly (4.9); figure 4.7's finished runs against size.
# Thesis values: noise 2 %, 50,000 steps, 10 runs per point.
title: "alpha-algorithm: connectivity and finished runs against swarm size (alpha = 6)"
base: ../scenarios/alpha.yaml
set: {alpha: 6, cadence: 100, noise: {level: 0.02}, sample_interval: 1000}
vary:
  robots: [7, 10, 20, 40, 60, 80, 100]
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
