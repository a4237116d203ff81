# The evolution-beta-algorithm (thesis ch. 6.3): every robot carries the same
# genome and a vector of transcription factors (TFs) on the simplex; TFs
# diffuse through the broadcasts; TF1-TF2 change the speed, TF3-TF4 beta,
# TF5-TF6 switch red. No beacon. The thesis's GA (table 6.41: population 90,
# best 30, 2 runs of 200,000 steps per genome, 2 % noise) searches genomes;
# it has no genome to print, so this one is a hand-made example [chosen]:
#   gene 1: always express TF7 (index 6), which diffuses (above 0.4);
#   gene 2: always express TF10 (index 9), less, which stays home (below 0.4);
#   gene 3: TF7 in [0.6, 1]: express TF3 (beta up);
#   gene 4: TF7 below 0.6: express TF4 (beta down).
# Diffusion gives each robot TF7 / (its neighbour count) from every neighbour,
# so robots with more neighbours than theirs gather TF7: on a static
# 20-robot graph (a sketch of the mechanism in Python) the well-connected
# robots went to beta 10 and the others to beta 1. Every constant of the
# mechanism is [chosen] (robot_agent/core/evolution.hpp); the values below are
# the defaults except diffusion_threshold.
algorithm: evolution
robots: 20
beta: 2
cadence: 100
noise: {level: 0.02}
steps: 200000
sample_interval: 5000
evolution:
  #        promoter  reg1 reg2 fn fn  interval1  interval2  TF  amount
  genome: [0,        6,   6,   2, 1,  0, 100,    0, 100,    6,  50,
           0,        9,   9,   2, 1,  0, 100,    0, 100,    9,  30,
           0,        6,   6,   0, 0,  60, 100,   0, 100,    2,  20,
           0,        6,   6,   2, 0,  60, 100,   0, 100,    3,  20]
  tf_count: 10
  promoter_threshold: 10
  max_genes: 100
  expression_rate: 0.1
  decay: 0.01
  diffusion_threshold: 0.4   # default 0.1
  diffusion_fraction: 0.2
  switch_threshold: 0.05
  speed_step: 0.1
  speed_min: 0.1
  speed_max: 1.0
  beta_step: 1
  beta_min: 1
  beta_max: 10
