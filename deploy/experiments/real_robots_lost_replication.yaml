# Figs. 4.37-4.41 again, on fresh seeds: real_robots_lost (the robot left
# alone at a 7-robot run's first split) over 400 new runs of one cell of
# real_robots.yaml (7 robots, beta 2, cadence 100, its keys otherwise), seeds
# 21-420 (real_robots.yaml has 1-20). Added after real_robots_lost's result
# (p 0.0063 over the pooled 7-robot cells), to tell a property of the
# emulated robots from chance: the same rule, a sample of its own.
title: "which robot is lost first, 7 identical robots, fresh seeds (real_robots.yaml's cell robots 7, beta 2)"
base: ../scenarios/default.yaml
set: {ir_range: 16, turn_rate: 4.2, noise: {level: 0.1}, sample_interval: 1000, robots: 7, beta: 2, cadence: 100}
vary:
  label: [beta]
seeds: 21-420
steps: 100000
measures: [edge_connectivity]
quick: {seeds: [21], steps: 3000}
