# The concentric-beta-algorithm (thesis ch. 6.1): beta by group, group = id
# mod 3. Table 6.7's values: 20 (or 60) robots, cadence 100, betas (7, 3, 1)
# or (7, 1), 500,000 steps sampled every 5,000. Two groups: --set
# 'group_betas=[7, 1]' (one third at 7, two thirds at 1). Higher-beta groups
# should end nearer the centroid (fig. 6.8-6.12).
algorithm: concentric
robots: 20
group_betas: [7, 3, 1]
cadence: 100
noise: {level: 0.02}
steps: 500000
sample_interval: 5000
