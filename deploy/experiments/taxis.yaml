# Thesis figures 5.7 and 5.8 (ch. 5.4.1): with beta = 1 almost every taxis
# run ends disconnected (5.8: most beta = 1 values empty); with beta = 2 or 3
# most runs stay connected and the swarm moves toward the beacon, best near
# 20 robots and beta = 2 (5.7). Thesis values (table 5.6): noise 2 %,
# 1,000,000 steps, 5 runs per point, beacon 1,000 units north.
title: "taxis: progress toward the beacon and successful runs against beta and swarm size"
base: ../scenarios/taxis.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 10000}
vary:
  beta: [1, 2, 3]
  robots: [10, 20, 40]
seeds: 1-5
steps: 1000000
measures: [progress, beacon_distance, edge_connectivity]
quick: {seeds: [1], steps: 3000}
