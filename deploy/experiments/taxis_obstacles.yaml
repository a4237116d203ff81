# Thesis figures 5.9, 5.11, 5.12, 5.14 (ch. 5.4.1, with obstacles): beta = 1
# "shows the same brittleness"; swarms of 10 and 20 robots at beta = 2 move
# through the gaps; at beta = 3 swarms larger than N = 7 are trapped in front
# of them, "N = 7 with beta = 3 ... better performance with than without the
# obstacles"; larger swarms at beta = 2 tend to break (5.10); connectivity
# "does not seem to be affected by the presence of obstacles" (5.12) and
# odometry is not sensitive to them (5.14). The thesis's obstacles
# (`obstacles: thesis_gaps`, ch. 5.3). Sizes 7-40 here: 60 robots x 1,000,000
# steps with obstacles did not fit this record's compute (taxis.yaml has 60
# without them). Values as taxis.yaml (table 5.6).
title: "taxis through obstacles: progress and successful runs against beta and swarm size"
base: ../scenarios/taxis_gaps.yaml
set: {cadence: 100, noise: {level: 0.02}, sample_interval: 10000}
vary:
  beta: [1, 2, 3]
  robots: [7, 10, 20, 40]
seeds: 1-5
steps: 1000000
measures: [progress, beacon_distance, edge_connectivity]
windows:
  connected: final
  progress: final
  edge_connectivity: whole
  forward: whole
  turn: whole
quick: {seeds: [1], steps: 3000}
