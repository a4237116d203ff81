# Thesis figures 4.20, 4.21 and 4.22 (ch. 4.3.2): with noise from 0 to 10 %
# connectivity drops a little, hardly at beta = 2, clearly at beta = 5 (4.20);
# "there is no difference in the proportion of success" (4.21); forward time
# falls and turning rises almost linearly (4.22). 20 robots, cadence 100,
# 100,000 steps (table 4.15). The noise is raised "in communication,
# proximity sensors and actuators simultaneously": noise.level (message loss,
# actuators, light) and noise.ir (IR false readings) go together here.
# 30 runs per point where the thesis ran 10: Fisher's exact test on 10 runs
# per cell sees only drops of about half the runs (deploy/experiments/README.md).
# Measures as the thesis takes them: averaged over the whole run (window
# `whole`); success: connected at the end (`connected_final`) beside the
# monitor's `successful`.
title: "beta-algorithm: connectivity, success and odometry against noise (n = 20)"
base: ../scenarios/default.yaml
set: {robots: 20, cadence: 100, sample_interval: 1000}
zip:
  noise.level: [0, 0.02, 0.04, 0.06, 0.08, 0.1]
  noise.ir: [0, 0.02, 0.04, 0.06, 0.08, 0.1]
vary:
  beta: [2, 5]
seeds: 1-30
steps: 100000
measures: [edge_connectivity, vertex_connectivity, area_per_robot]
windows:
  connected: final
  edge_connectivity: whole
  vertex_connectivity: whole
  forward: whole
  turn: whole
  area_per_robot: whole
quick: {seeds: [1], steps: 3000}
