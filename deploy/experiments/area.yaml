# Thesis figures 4.45 and 4.46 (ch. 4.4): the area the swarm covers falls as
# beta rises and grows linearly with swarm size (4.45); the area per robot
# falls with swarm size, with the same slope against beta for every size
# (4.46). Cadence 100, noise 2 %, 100,000 steps, 10 runs per point. The upper
# and lower estimators of appendices A and B are recorded too (area_upper,
# area_lower).
title: "beta-algorithm: area against beta and swarm size"
base: ../scenarios/default.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 1000}
vary:
  robots: [10, 20, 40, 60, 80, 100]
  beta: [1, 2, 5, 10]
seeds: 1-10
steps: 100000
measures: [area, area_per_robot, area_upper, area_lower]
quick: {seeds: [1], steps: 3000}
