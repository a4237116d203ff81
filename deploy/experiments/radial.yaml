# Thesis figures 6.15 and 6.18 (ch. 6.1.4): radial segregation, beta by the
# lost robot's group (own group 7, preferred group b = 2 to 5, other 1), n =
# 60. Topology A (each group prefers the next): every pair of groups shows
# similar mean minimum distances, "qualitatively different from the
# non-segregated case, diminishing towards the default with increasing
# intermediate beta" (6.15). Topology B (a chain 0-1-2, group 1 preferred by
# both others): "the mean minimum distances for the pair 0-2 are clearly
# larger than for the pair 0-1 or 1-2", and do not level down with b (6.18).
# Table 6.7 values: noise 2 %, 500,000 steps, 5 runs, connected runs only.
# The measure: the mean of the last 10 samples (`last:10`) and, for the
# comparison with the non-segregated start, the last sample over the mean of
# the first 10 (`over_first:10`).
title: "radial segregation: mean minimum distances between groups against the preferred beta"
base: ../scenarios/radial_b.yaml
set: {robots: 60, cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  radial_betas: [[7, 2, 1], [7, 3, 1], [7, 4, 1], [7, 5, 1]]
  radial_preset: [topology_b, topology_a]
seeds: 1-5
steps: 500000
measures: [mindist_0_1, mindist_1_2, mindist_0_2, mindist_2_0]
windows:
  connected: final
  mindist_0_1: [last:10, over_first:10]
  mindist_1_2: [last:10, over_first:10]
  mindist_0_2: [last:10, over_first:10]
  mindist_1_0: [last:10, over_first:10]
  mindist_2_1: [last:10, over_first:10]
  mindist_2_0: [last:10, over_first:10]
quick: {seeds: [1], steps: 3000}
