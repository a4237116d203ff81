# The taxis-beta-algorithm (thesis ch. 5, fig. 5.4): a robot that sees the
# beacon is red and says so; losing a red neighbour always triggers BACK.
# Table 5.6's values: 20 robots, cadence 100, 2 % noise, beta 2 (1 or 2),
# 1,000,000 steps, sampled every 10,000; the beacon 1,000 units north of the
# start centre (ch. 5.3.1). Progress: centroid_y in metrics.csv.
algorithm: taxis
robots: 20
beta: 2
cadence: 100
noise: {level: 0.02}
steps: 1000000
sample_interval: 10000
beacon: {enabled: true, x: 0, y: 1000}
