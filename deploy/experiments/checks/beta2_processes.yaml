# Cross-check of beta.yaml's in-process runs: its beta = 2 column (every size),
# seed 1, as real multi-process runs (swarm sweep checks/beta2_processes.yaml
# --engine processes); metrics.csv and poses.csv compared with cmp against the
# in-process runs of the same cells (data/beta/check.csv).
# Thesis figures 4.16, 4.18, 4.19 (ch. 4.3.2) and 4.45, 4.46 (ch. 4.4; the
# same runs): edge connectivity rises sharply with beta and levels off
# between 5 and 10, with little dependence on swarm size, smaller swarms
# slightly lower (4.16); beta = 1 is not enough for coherence, beta = 2 is
# already very good, "most of the runs completing with a connected swarm"
# (4.18); odometry shares against beta and size (4.19); the area falls with
# beta and grows linearly with size, the area per robot falls with size
# (4.45, 4.46).
# The thesis's grid, read off the axes of figs. 4.16, 4.18, 4.19 and 4.45:
# n = 7, 10, 20, 40, 60, 80, 100 robots and beta = 1, 2, 3, 4, 5, 10, 20, 40.
# Its values (table 4.15): cadence 100, "random noise 2%", 100,000 steps, 10
# runs per point; each measure "recorded once every 1000 steps and averaged
# over the whole run" (ch. 4.3.1): the windows `whole` below; a successful run
# is "a run that ends with a connected swarm": `connected_final` (1 or 0).
# Noise: 2 % on message loss, actuators and light; IR false readings stay 0
# here, because IR flips drawn per step at 2 % break coherence by themselves
# (readings/README.md: ir_per_reading, 8 of 30 at beta 2) where the thesis
# never saw that; noise.yaml raises IR noise with the rest, as the thesis does.
title: "beta-algorithm: connectivity, success, odometry and area against beta and swarm size"
base: ../../scenarios/default.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 1000}
vary:
  beta: [2]
  robots: [7, 10, 20, 40, 60, 80, 100]
seeds: [1]
steps: 100000
mode: lockstep
measures: [edge_connectivity, vertex_connectivity, area_per_robot]
windows:
  connected: final
  edge_connectivity: whole
  vertex_connectivity: whole
  forward: whole
  turn: whole
  area: whole
  area_per_robot: whole
quick: {seeds: [1], steps: 3000}
