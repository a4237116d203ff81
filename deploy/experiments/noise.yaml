# Thesis figures 4.20, 4.21 and 4.22 (ch. 4.3.2): with noise from 0 to 10 %
# connectivity drops a little, hardly at beta = 2, clearly at beta = 5 (4.20);
# the share of successful runs does not change (4.21); forward time falls and
# turning rises almost linearly (4.22). 20 robots, cadence 100, 100,000 steps,
# 10 runs per point. The thesis raises noise "in communication, proximity
# sensors and actuators simultaneously"; noise.level here sets message loss,
# actuator and light noise, while IR false readings stay 0 (robot_agent/README.md: per-
# step IR flips at 2 % alone break coherence, which the thesis never saw).
# `--set noise.ir=...` adds them.
title: "beta-algorithm: connectivity, success and odometry against noise (n = 20)"
base: ../scenarios/default.yaml
set: {robots: 20, cadence: 100, sample_interval: 1000}
vary:
  noise.level: [0, 0.02, 0.04, 0.06, 0.08, 0.1]
  beta: [2, 5]
seeds: 1-10
steps: 100000
measures: [edge_connectivity, vertex_connectivity, area_per_robot]
quick: {seeds: [1], steps: 3000}
