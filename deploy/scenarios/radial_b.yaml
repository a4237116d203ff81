# The radial-beta-algorithm (thesis ch. 6.1), topology B: a chain 0 - 1 - 2,
# group 1 preferred by both others (and preferring both [chosen]). Groups 0
# and 2 should end farther apart than 0-1 or 1-2 (fig. 6.18).
# own group 7, preferred 3 (thesis: 2 to 5), other 1; 500,000 steps.
algorithm: radial
robots: 20
radial_preset: topology_b
radial_betas: [7, 3, 1]     # own, preferred, other
cadence: 100
noise: {level: 0.02}
steps: 500000
sample_interval: 5000
