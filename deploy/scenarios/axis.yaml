# The axis-beta-algorithm (thesis ch. 6.2): taxis plus a speed difference.
# speed_ratio s > 0: red robots move at 1/s of the speed (horizontal axis,
# axial_ratio < 1); s < 0: the others at 1/|s| (vertical axis, axial_ratio > 1).
# Table 6.24's values: 20 (or 60) robots, cadence 100, 2 % noise, beta 2,
# ratio -10 or 10, 500,000 steps sampled every 5,000.
algorithm: axis
robots: 20
beta: 2
speed_ratio: 10
cadence: 100
noise: {level: 0.02}
steps: 500000
sample_interval: 5000
beacon: {enabled: true, x: 0, y: 1000}
