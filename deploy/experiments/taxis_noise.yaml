# Thesis figures 5.15-5.20 (ch. 5.4.2, "influence of noise"), in two steps:
# first "noise will be increased on all possible sources of noise
# simultaneously, namely noise on actuators, avoidance sensors,
# communication device and illumination sensor" (5.15-5.17: a strong
# degradation of progress, possibly negative at 10 %; connectivity
# maintained; odometry turns more); then "noise on communication will be
# fixed at a level of 2% and only the remaining sources will be varied"
# (5.18-5.20: the degradation "greatly reduced", no drop of connectivity,
# odometry constant). beta = 2, 20 robots (fig. 5.18 also draws 60 robots:
# not run here, for compute), 1,000,000 steps, 5 runs. `label` names the
# step: all = every source at the level, radio_2 = message loss fixed at 2 %.
title: "taxis against noise: every source together, and with message loss fixed at 2 %"
base: ../scenarios/taxis.yaml
set: {robots: 20, beta: 2, cadence: 100, sample_interval: 10000}
zip:
  label: [all, all, all, all, radio_2, radio_2, radio_2, radio_2]
  noise.level: [0, 0.02, 0.05, 0.1, 0, 0.02, 0.05, 0.1]
  noise.ir: [0, 0.02, 0.05, 0.1, 0, 0.02, 0.05, 0.1]
  noise.message_loss: [0, 0.02, 0.05, 0.1, 0.02, 0.02, 0.02, 0.02]
seeds: 1-5
steps: 1000000
measures: [progress, edge_connectivity]
windows:
  connected: final
  progress: final
  edge_connectivity: whole
  forward: whole
  turn: whole
quick: {seeds: [1], steps: 3000}
