# Thesis figures 6.17 and 6.20 (ch. 6.1.4, n = 60): "noise, as expected,
# diminishes the segregation measures towards the non-segregated case, with
# gentle degradation" (topology A, 6.17); in topology B "the mean minimum
# distance for the non-neighbouring pair 0-2 always stays above the others"
# (6.20). Preferred beta 3; noise on every source together at 0, 5, 10 % (2 %
# is radial.yaml's cell), 500,000 steps, 5 runs (as the thesis).
title: "radial segregation against noise (n = 60, preferred beta 3)"
base: ../scenarios/radial_b.yaml
set: {robots: 60, radial_betas: [7, 3, 1], cadence: 100, sample_interval: 5000}
vary:
  radial_preset: [topology_b, topology_a]
zip:
  noise.level: [0, 0.05, 0.1]
  noise.ir: [0, 0.05, 0.1]
seeds: 1-5
steps: 500000
measures: [mindist_0_1, mindist_1_2, mindist_0_2]
windows:
  connected: final
  mindist_0_1: [last:10, over_first:10]
  mindist_1_2: [last:10, over_first:10]
  mindist_0_2: [last:10, over_first:10]
  mindist_1_0: [last:10, over_first:10]
  mindist_2_1: [last:10, over_first:10]
  mindist_2_0: [last:10, over_first:10]
quick: {seeds: [1], steps: 3000}
