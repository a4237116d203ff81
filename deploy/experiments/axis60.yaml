# Thesis figures 6.32-6.34 (ch. 6.2.3) at N = 60: the same transition of the
# axial ratio from negative to positive speed ratios, "though to different
# extent"; for positive ratios "in the larger swarm (N = 60) connectivity
# remains more or less constant" and fewer runs end well (6.34). Ratios -20,
# -10, 0, 10, 20 of the axis (the others are axis.yaml's at N = 20; 60
# robots x 500,000 steps at every ratio did not fit this record's compute).
# Table 6.24 values otherwise.
title: "axis formation: axial ratio against speed ratio (N = 60)"
base: ../scenarios/axis.yaml
set: {robots: 60, beta: 2, cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  speed_ratio: [-20, -10, 0, 10, 20]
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
