# The real-robot chapter (ch. 4.3.4, 4.3.5; figs. 4.26-4.36), emulated: the
# thesis's runs (table 4.26: 2, 4, 6, 7 robots at beta 2; 7 robots at beta
# 0-6; 7 robots at cadence 50-200) with what it names as the real robots'
# differences from its simulation:
#   - "r = 5 in simulation and r = 2.5 for real robots": the communication
#     range over the avoidance range, so ir_range = comm_range / 2.5 = 16;
#   - the U-turn is shorter than a cadence ("the real robot takes an average
#     of 1.5 seconds to perform a U-turn" where a cadence of 100 is "a message
#     sending lapse of 3 and a half seconds"): 180 degrees in 43 steps of a
#     100-step cadence, turn_rate 4.2 degrees per step (the simulation: 180
#     steps, longer than a cadence: the "pseudo-refractory state");
#   - heavy message loss ("real robots are experiencing a higher level of
#     noise"): noise 10 % on radio, actuators and light.
# The measure: the step of the first visible split (`disconnected_at`, the
# monitor's first step of a disconnection lasting 10 cadences; empty: none in
# 100,000 steps), against the thesis's run length; odometry (4.31, 4.33,
# 4.36). Claims: a much lower performance than the simulation at 7 robots
# (the beta grid's 7-robot cells); the forward share falls with size (4.31);
# beta still tunes connectivity (4.32); run length falls with cadence
# (4.35); the area per robot falls with size (4.49) and with beta (4.50) and
# shows no sensitivity to the cadence (4.51). 20 runs per point (the thesis:
# 8-15).
title: "the real-robot chapter, emulated: run length and odometry against size, beta and cadence"
base: ../scenarios/default.yaml
set: {ir_range: 16, turn_rate: 4.2, noise: {level: 0.1}, sample_interval: 1000}
zip:
  label: [size, size, size, size, beta, beta, beta, beta, beta, beta, beta, cadence, cadence, cadence]
  robots: [2, 4, 6, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7]
  beta: [2, 2, 2, 2, 0, 1, 2, 3, 4, 5, 6, 2, 2, 2]
  cadence: [100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 50, 150, 200]
seeds: 1-20
steps: 100000
measures: [edge_connectivity, forward, turn]
windows:
  connected: final
  edge_connectivity: whole
  forward: whole
  turn: whole
  area_per_robot: whole
quick: {seeds: [1], steps: 3000}
