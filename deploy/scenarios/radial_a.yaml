# The radial-beta-algorithm (thesis ch. 6.1), topology A: beta depends on the
# lost robot's group; each group prefers the next, cyclically (0 -> 1 -> 2 -> 0).
# own group 7, preferred group 3 (the thesis varies it from 2 to 5), other 1.
# Table 6.7's run values: 500,000 steps sampled every 5,000.
algorithm: radial
robots: 20
radial_preset: topology_a
radial_betas: [7, 3, 1]     # own, preferred, other
cadence: 100
noise: {level: 0.02}
steps: 500000
sample_interval: 5000
