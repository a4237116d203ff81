# The readings search, stage 1c (issue 26): RANDOM as the reconnection turn of
# ch. 4.2.1 ("If no message is received within a certain time, each robot
# assumes it is out of range (B) and reacts immediately by turning 180 degrees
# in order to reconnect (C). Then as soon as it receives a message it chooses
# a new random heading (D)"): k > lastK turns at random only after a BACK
# (readings.random_turn: after_back), alone and with the worded noise. Grid as
# screen.yaml: beta 1, 2 x noise 0, 2, 10 % x 30 seeds, 20 robots.
title: "readings search, stage 1c: RANDOM after a BACK (20 robots)"
base: ../../scenarios/default.yaml
set: {robots: 20, cadence: 100, sample_interval: 1000, check_interval: 100, readings.random_turn: after_back}
zip:
  - label: [after_back, after_back_worded]
    readings.message_loss: [per_delivery, per_broadcast]
    readings.actuator_noise: [per_step, per_manoeuvre]
vary:
  beta: [2, 1]
  noise.level: [0, 0.02, 0.1]
seeds: 1-30
steps: 100000
measures: [edge_connectivity, turn, area_per_robot]
quick: {seeds: [1], steps: 3000}
