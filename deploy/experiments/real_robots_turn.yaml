# The thesis's own hypothesis for its real robots (ch. 4.3.4): "it seems very
# likely that dividing the turning speed of the real robot by 3 or 4 would be
# beneficial to the swarm coherence", because a U-turn shorter than a
# cadence leaves the pseudo-refractory state "out of reach". The emulated
# real robots of real_robots.yaml (7 robots, beta 2, ir_range 16, 10 %
# noise), the turn rate divided by 1, 2, 3 and 4 (a U-turn of 43, 86, 129 and
# 171 steps against a cadence of 100). The measure: the step of the first
# visible split (`disconnected_at`); the claim holds when it comes later, and
# more runs stay connected, as the turn slows. 20 runs per point.
title: "emulated real robots: the first split against the turning speed"
base: ../scenarios/default.yaml
set: {robots: 7, beta: 2, cadence: 100, ir_range: 16, noise: {level: 0.1}, sample_interval: 1000}
vary:
  turn_rate: [4.2, 2.1, 1.4, 1.05]
seeds: 1-20
steps: 100000
measures: [edge_connectivity, forward, turn]
windows:
  connected: final
  edge_connectivity: whole
  forward: whole
  turn: whole
quick: {seeds: [1], steps: 3000}
