# Thesis figures 4.58 to 4.63 (ch. 4.5.3): robots that call themselves
# insiders lie nearer the swarm's centroid than the swarm's mean, outsiders
# farther, over swarm sizes (4.58); the shares of selected robots (4.59); the
# separation survives noise. Localisation-beta at beta = 2, cadence 100,
# 100,000 steps, 10 runs per point.
title: "localisation: insiders' and outsiders' distance to the centroid against swarm size and noise"
base: ../scenarios/localisation.yaml
set: {beta: 2, cadence: 100, sample_interval: 1000}
vary:
  robots: [10, 20, 40, 60]
  noise.level: [0, 0.02, 0.05, 0.1]
seeds: 1-10
steps: 100000
measures: [insider_distance, outsider_distance, swarm_distance, insider_share, outsider_share]
quick: {seeds: [1], steps: 3000}
