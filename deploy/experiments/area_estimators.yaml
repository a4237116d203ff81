# Thesis figures 4.53-4.57 (ch. 4.4.4, area coverage estimators): from the
# degrees alone, an upper and a lower estimate of the area the swarm covers.
# Averaged over a run they bound the area (4.53); normalised per robot, the
# lower bound barely follows the area's fall with size and the upper bound
# rises where the area per robot falls (4.54); the contraction with beta is
# not seen in the estimators (4.55); during a run they are not strict bounds:
# the area occasionally exceeds the upper or falls below the lower (4.56);
# noise has no substantial influence on them (4.57: area_noise.yaml). "Runs
# lasted 100,000 steps and 5 runs were needed". Sizes from the beta grid's
# axes (4.16) and betas 1-10, noise 2 %.
title: "area and its two estimators against swarm size and beta"
base: ../scenarios/default.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 1000}
vary:
  beta: [1, 2, 3, 5, 10]
  robots: [7, 10, 20, 40, 60, 100]
seeds: 1-5
steps: 100000
measures: [area, area_packed, area_upper]
windows:
  connected: final
  area: whole
  area_packed: whole
  area_upper: whole
  area_per_robot: whole
quick: {seeds: [1], steps: 3000}
