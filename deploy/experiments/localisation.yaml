# Thesis figures 4.58-4.61 (ch. 4.5.3, spatial selection): over swarm size and
# beta, robots that call themselves insiders (a degree above every
# neighbour's) lie nearer the centroid than the swarm's mean distance, and
# outsiders (below every neighbour's) farther: "a clear separation" (4.58);
# insiders are less frequent than outsiders (4.59); at n = 60 a smaller beta
# (1 against 3) "lowers the performance of the selection": the difference
# between the distances is reduced (4.60, 4.61: the cells robots = 60, beta
# = 1 and 3 of this grid, whose metrics.csv are the runs over time).
# Values as ch. 4.3 (table 4.15: cadence 100, noise 2 %, 100,000 steps);
# sizes and betas from the beta grid's axes (4.16) up to 60 robots, 5 runs per
# point here (the thesis: 10) for compute. Means over the whole run (`whole`).
title: "localisation: insiders' and outsiders' distance to the centroid against swarm size and beta"
base: ../scenarios/localisation.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 1000}
vary:
  beta: [1, 2, 3, 5, 10]
  robots: [7, 10, 20, 40, 60]
seeds: 1-5
steps: 100000
measures: [insider_distance, outsider_distance, swarm_distance, insider_share, outsider_share]
windows:
  connected: final
  insider_distance: whole
  outsider_distance: whole
  swarm_distance: whole
  insider_share: whole
  outsider_share: whole
quick: {seeds: [1], steps: 3000}
