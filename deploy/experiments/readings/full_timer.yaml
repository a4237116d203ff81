# The readings search, stage 2c (issue 26): the three readings with the
# per-neighbour timer at 20 robots, beta 1 and 2 (the betas the criterion
# reads) and noise 0, 2, 5, 10 %; beta 3 was cut to leave the machine to the
# thesis-grid sweeps of ../README.md. Their runs of stage 1
# (screen.yaml) were made before the timer counted from the step a message was
# sent (commit history: "Messages now carry the step they were sent") and were
# discarded; these runs replace them. Labels and keys as in screen.yaml:
#   timer150         neighbours kept by a per-neighbour timer of 150 steps, not by rounds
#   (timer_persist, timer150 + persistent, is not run: with a timer a neighbour
#   unheard for a round already keeps its last list until the timer ends, so
#   the two readings are the same rule; the check is in README.md beside this file)
#   timer_new_id     timer150 + new_id
#   tolerant         worded_noise + timer150 + persistent + new_id
title: "readings search, stage 2c: the timer readings (20 robots)"
base: ../../scenarios/default.yaml
set: {robots: 20, cadence: 100, sample_interval: 1000, check_interval: 100, readings.timeout_steps: 150}
zip:
  - label: [timer150, timer_new_id, tolerant]
    readings.message_loss: [per_delivery, per_delivery, per_broadcast]
    readings.actuator_noise: [per_step, per_step, per_manoeuvre]
    readings.neighbour_map: [round, round, persistent]
    readings.random_turn: [degree_rise, new_id, new_id]
vary:
  beta: [2, 1]
  noise.level: [0, 0.02, 0.05, 0.1]
seeds: 1-30
steps: 100000
measures: [edge_connectivity, turn, area_per_robot]
quick: {seeds: [1], steps: 3000}
