# Thesis figures 6.31 to 6.33 (ch. 6.2): axis formation. With speed ratio
# -10 (the robots that do not see the beacon slowed) the swarm stretches
# toward the beacon (axial ratio > 1), with +10 (the lit robots slowed) it
# spreads across (< 1), with a sharp transition around 0 (6.32); edge
# connectivity against the ratio (6.33). 20 robots, beta 2, noise 2 %,
# 500,000 steps, 5 runs per point.
title: "axis formation: axial ratio against speed ratio"
base: ../scenarios/axis.yaml
set: {robots: 20, beta: 2, cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  speed_ratio: [-10, -5, -2, 0, 2, 5, 10]
seeds: 1-5
steps: 500000
measures: [axial_ratio, edge_connectivity, area_per_robot]
quick: {seeds: [1], steps: 3000}
