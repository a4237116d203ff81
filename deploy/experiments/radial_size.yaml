# Thesis figures 6.16 and 6.19 (ch. 6.1.4): over swarm sizes, the behaviour
# of radial segregation "is similar for all swarm sizes" (topology A, 6.16),
# and topology B shows "a good scalability": the non-neighbouring pair 0-2
# farthest apart at every size (6.19). Sizes 20 and 40 here (60 is
# radial.yaml's), preferred beta 3, 500,000 steps, 5 runs.
title: "radial segregation over swarm sizes (preferred beta 3)"
base: ../scenarios/radial_b.yaml
set: {radial_betas: [7, 3, 1], cadence: 100, noise: {level: 0.02}, sample_interval: 5000}
vary:
  radial_preset: [topology_b, topology_a]
  robots: [20, 40]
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
