# The readings search, stage 1 (issue 26): every reading of the thesis's beta
# round and noise that its text allows, alone and in the plausible
# combinations, at beta 1 and 2 and noise 0, 2 and 10 %, 20 robots, 30 seeds,
# 100,000 steps (the thesis's run: ch. 4.3.1, table 4.15). The criterion that
# ranks them was written down before any of these runs (README.md beside this
# file); stage 2 (full.yaml, full60.yaml) runs the full grid for the chosen
# reading and for the literal one. Each reading and the passage it reads:
# robot_agent/README.md, "Readings of the thesis as keys".
#   literal          today's rules: fig. 4.13's pseudo-code, loss per delivery,
#                    actuator error per step, neighbours per round
#   per_broadcast    "loss of the entire message" (ch. 3.2): one draw per broadcast
#   per_manoeuvre    "errors of 10 % on the distance or angle travelled": one error per manoeuvre
#   plus_one         the count one higher (ch. 4.2.3: a cut vertex prevented only for beta >= 2)
#   remaining        nShared over "its remaining neighbours" only (ch. 4.2.3)
#   persistent       a neighbour unheard this round still gives its last list
#   new_id           RANDOM only when an id never heard before appears
#   reappearing      RANDOM for every id not in the last round's list
#   timer150         neighbours kept by a per-neighbour timer of 150 steps, not by rounds
#   arc              avoidance SPIN on an arc, not on the spot
#   worded_noise     per_broadcast + per_manoeuvre (the noise as the text words it)
#   timer_persist    timer150 + persistent
#   timer_new_id     timer150 + new_id
#   tolerant         worded_noise + timer150 + persistent + new_id
title: "readings search, stage 1: successful runs of 30 (20 robots)"
base: ../../scenarios/default.yaml
set: {robots: 20, cadence: 100, sample_interval: 1000, check_interval: 100}
zip:
  - label: [literal, per_broadcast, per_manoeuvre, plus_one, remaining, persistent, new_id, reappearing, timer150, arc, worded_noise, timer_persist, timer_new_id, tolerant]
    readings.message_loss: [per_delivery, per_broadcast, per_delivery, per_delivery, per_delivery, per_delivery, per_delivery, per_delivery, per_delivery, per_delivery, per_broadcast, per_delivery, per_delivery, per_broadcast]
    readings.actuator_noise: [per_step, per_step, per_manoeuvre, per_step, per_step, per_step, per_step, per_step, per_step, per_step, per_manoeuvre, per_step, per_step, per_manoeuvre]
    readings.beta_count: [shared, shared, shared, shared_plus_one, shared, shared, shared, shared, shared, shared, shared, shared, shared, shared]
    readings.shared_among: [current, current, current, current, remaining, current, current, current, current, current, current, current, current, current]
    readings.neighbour_map: [round, round, round, round, round, persistent, round, round, round, round, round, persistent, round, persistent]
    readings.random_turn: [degree_rise, degree_rise, degree_rise, degree_rise, degree_rise, degree_rise, new_id, reappearing_id, degree_rise, degree_rise, degree_rise, degree_rise, new_id, new_id]
    readings.timeout_steps: [0, 0, 0, 0, 0, 0, 0, 0, 150, 0, 0, 150, 150, 150]
    readings.spin: [on_spot, on_spot, on_spot, on_spot, on_spot, on_spot, on_spot, on_spot, on_spot, arc, on_spot, on_spot, on_spot, on_spot]
vary:
  beta: [2, 1]
  noise.level: [0, 0.02, 0.1]
seeds: 1-30
steps: 100000
measures: [edge_connectivity, turn, area_per_robot]
quick: {seeds: [1], steps: 3000}
