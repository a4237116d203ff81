# The readings search, stage 1b (issue 26): the leading reading of stage 1
# (random_turn: new_id) with the proximity sensors noisy at the noise level
# under each way of drawing the false readings ("noise in communication,
# proximity sensors and actuators simultaneously", ch. 4.3.2). Grid as
# screen_ir.yaml: beta 1, 2 x noise 0, 2, 10 % x 30 seeds, 20 robots.
title: "readings search, stage 1b: new_id with IR noise at the level (20 robots)"
base: ../../scenarios/default.yaml
set: {robots: 20, cadence: 100, sample_interval: 1000, check_interval: 100, readings.random_turn: new_id}
zip:
  - label: [new_id_ir_per_reading, new_id_ir_per_decision, new_id_ir_false_pos]
    readings.sensor_noise: [per_reading, per_decision, false_positive]
  - noise.level: [0, 0.02, 0.1]
    noise.ir: [0, 0.02, 0.1]
vary:
  beta: [2, 1]
seeds: 1-30
steps: 100000
measures: [edge_connectivity, turn, area_per_robot]
quick: {seeds: [1], steps: 3000}
