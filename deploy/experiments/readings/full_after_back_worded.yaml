# The readings search, stage 2b (issue 26): the best faithful reading of
# stage 1 (README.md beside this file: RANDOM only after a BACK, ch. 4.2.1;
# loss of the entire message, ch. 3.2.2; one actuator error per manoeuvre,
# ch. 3.2.1) over the full grid at 20 robots: beta 1, 2, 3 x noise 0, 2, 5,
# 10 % x 30 seeds, 100,000 steps.
title: "readings search, stage 2b: after_back with the worded noise (20 robots)"
base: ../../scenarios/default.yaml
set: {robots: 20, cadence: 100, sample_interval: 1000, check_interval: 100, readings.random_turn: after_back,
      readings.message_loss: per_broadcast, readings.actuator_noise: per_manoeuvre}
zip:
  - label: [after_back_worded]
vary:
  beta: [2, 1, 3]
  noise.level: [0, 0.02, 0.05, 0.1]
seeds: 1-30
steps: 100000
measures: [edge_connectivity, turn, area_per_robot]
quick: {seeds: [1], steps: 3000}
