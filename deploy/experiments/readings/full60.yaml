# The readings search, stage 2 (issue 26): the literal reading and the
# leading reading of stage 1 (new_id) over the full grid
# the issue asks for: beta 1, 2, 3 x noise 0, 2, 5, 10 % x 30 seeds,
# 60 robots, 100,000 steps (thesis: figs. 4.18, 4.21; table 4.15).
title: "readings search, stage 2: successful runs of 30 (60 robots)"
base: ../../scenarios/default.yaml
set: {robots: 60, cadence: 100, sample_interval: 1000, check_interval: 100}
zip:
  - label: [literal, new_id]
    readings.random_turn: [degree_rise, new_id]
vary:
  beta: [2, 1, 3]
  noise.level: [0, 0.02, 0.05, 0.1]
seeds: 1-30
steps: 100000
measures: [edge_connectivity, turn, area_per_robot]
quick: {seeds: [1], steps: 3000}
