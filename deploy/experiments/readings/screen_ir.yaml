# The readings search, stage 1, the proximity-sensor readings (issue 26): the
# thesis adds noise "in communication, proximity sensors and actuators
# simultaneously" (ch. 4.3.2, figs. 4.20-4.22), so here the IR false readings
# follow the noise level (noise.ir = noise.level) under each way of drawing
# them (readings.sensor_noise), with the literal round. Same grid as
# screen.yaml: beta 1, 2 x noise 0, 2, 10 % x 30 seeds, 20 robots, 100,000 steps.
#   ir_per_reading   each sensor flips with p at every step
#   ir_per_decision  each sensor flips with p per cadence (p / 100 per step)
#   ir_false_pos     an off sensor turns on with p at every step; a real obstacle is never hidden
title: "readings search, stage 1 (IR at the noise level): successful runs of 30 (20 robots)"
base: ../../scenarios/default.yaml
set: {robots: 20, cadence: 100, sample_interval: 1000, check_interval: 100}
zip:
  - label: [ir_per_reading, ir_per_decision, ir_false_pos]
    readings.sensor_noise: [per_reading, per_decision, false_positive]
  - noise.level: [0, 0.02, 0.1]
    noise.ir: [0, 0.02, 0.1]
vary:
  beta: [2, 1]
seeds: 1-30
steps: 100000
measures: [edge_connectivity, turn, area_per_robot]
quick: {seeds: [1], steps: 3000}
