# The localisation-beta-algorithm (thesis ch. 4.5): beta's motion; at the end of
# each round a robot labels itself insider (degree >= every neighbour's) or
# outsider (degree <= every neighbour's). Table 4.15's values; 100,000 steps
# like section 4.3. Insiders should lie nearer the centroid than the swarm on
# average, outsiders farther (fig. 4.58): see poses.csv (insider, outsider).
algorithm: localisation
robots: 20
beta: 2
cadence: 100
noise: {level: 0.02}
steps: 100000
sample_interval: 1000
