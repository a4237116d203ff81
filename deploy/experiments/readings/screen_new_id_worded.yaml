# The readings search, stage 1b (issue 26): the leading reading of stage 1
# (random_turn: new_id) with the noise as the thesis words it: loss of the
# entire message (per_broadcast) and one actuator error per manoeuvre. Grid as
# screen.yaml: beta 1, 2 x noise 0, 2, 10 % x 30 seeds, 20 robots.
title: "readings search, stage 1b: new_id with the worded noise (20 robots)"
base: ../../scenarios/default.yaml
set: {robots: 20, cadence: 100, sample_interval: 1000, check_interval: 100, readings.random_turn: new_id,
      readings.message_loss: per_broadcast, readings.actuator_noise: per_manoeuvre}
zip:
  - label: [new_id_worded]
vary:
  beta: [2, 1]
  noise.level: [0, 0.02, 0.1]
seeds: 1-30
steps: 100000
measures: [edge_connectivity, turn, area_per_robot]
quick: {seeds: [1], steps: 3000}
