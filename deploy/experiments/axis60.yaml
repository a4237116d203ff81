# Thesis figures 6.32-6.34 (ch. 6.2.3) at N = 60: the same transition of the
# axial ratio from negative to positive speed ratios, "though to different
# extent"; for positive ratios "in the larger swarm (N = 60) connectivity
# remains more or less constant" and fewer runs end well (6.34). The nine
# ratios of axis.yaml (N = 20), -20 to 20, so 6.34 compares like with like.
# Table 6.24 values otherwise.
title: "axis formation: axial ratio against speed ratio (N = 60)"
base: ../scenarios/axis.yaml
set: {robots: 60, beta: 2, cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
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
