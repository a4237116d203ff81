# Readings of the thesis where it is silent (issue 13). With the default 2 %
# noise our rules keep beta = 2 coherent in about 6 of 10 runs of 20 robots,
# where the thesis (fig. 4.18, 4.21) has most runs connected and no drop of
# success with noise. Each position of the zip below changes one of the
# controller's unwritten choices from today's behaviour (the first position),
# 30 seeds each, to see which reading comes closest to the thesis:
#   back_turn: the BACK turn counter-clockwise (today) or to a random side;
#   spin_discards_decision: an avoidance spin at a round's end discards that
#     round's decision (today) or the decision waits for it;
#   clock_perturbation_share / _steps: 10 % of rounds by up to 10 steps (today),
#     none, or half of the rounds by up to 30;
#   lost_after_rounds: a neighbour is lost after 1 missed round (today), or 2;
# Two more readings are keys but not yet implemented (the loader refuses their
# non-default values): readings.actuator_noise: per_manoeuvre (the world draws
# the actuator error per step) and readings.message_loss: per_broadcast ("loss
# of the entire message", thesis ch. 3.2; the world draws loss per delivery).
title: "beta = 2, 20 robots, 2 % noise: successful runs under each reading of the thesis"
base: ../scenarios/default.yaml
set: {robots: 20, beta: 2, cadence: 100, noise: {level: 0.02}, sample_interval: 1000}
zip:
  label: [today, back_random, spin_keeps_decision, clock_none, clock_half_30, lost_after_2]
  readings.back_turn: [ccw, random, ccw, ccw, ccw, ccw]
  readings.spin_discards_decision: [true, true, false, true, true, true]
  readings.clock_perturbation_share: [0.1, 0.1, 0.1, 0, 0.5, 0.1]
  readings.clock_perturbation_steps: [10, 10, 10, 10, 30, 10]
  readings.lost_after_rounds: [1, 1, 1, 1, 1, 2]
seeds: 1-30
steps: 100000
measures: [edge_connectivity, vertex_connectivity, area_per_robot]
quick: {seeds: [1], steps: 3000}
