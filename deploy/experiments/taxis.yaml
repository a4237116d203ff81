# Thesis figures 5.7, 5.8, 5.12, 5.13 (ch. 5.4.1, "results with and without
# presence of obstacles"): with beta = 1 "almost all runs finish
# disconnected" (5.8); with beta = 2 or 3 most runs stay connected and "a net
# movement in the direction of the beacon is observable", best near N = 20
# and beta = 2 (5.7); edge connectivity keeps its tunability by beta (5.12);
# odometry (5.13). Sizes 7-60 as the text names them (N = 7 and the broken
# swarm of 60 robots, fig. 5.10). Thesis values (table 5.6): 20 robots,
# cadence 100, random noise 2 %, beta 1 or 2, 1,000,000 steps, 5 runs; "each
# value was recorded once every 10000 steps and, except for the progress
# measure, has been averaged over the whole run" (ch. 5.3): progress is the
# final sample (`final`), the rest `whole`.
title: "taxis: progress toward the beacon and successful runs against beta and swarm size"
base: ../scenarios/taxis.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 10000}
vary:
  beta: [1, 2, 3]
  robots: [7, 10, 20, 40, 60]
seeds: 1-5
steps: 1000000
measures: [progress, beacon_distance, edge_connectivity]
windows:
  connected: final
  progress: final
  edge_connectivity: whole
  forward: whole
  turn: whole
quick: {seeds: [1], steps: 3000}
