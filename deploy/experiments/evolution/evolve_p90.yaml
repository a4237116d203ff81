# Thesis figure 6.42 (ch. 6.3.3) at the thesis's population: the genetic
# algorithm of evolution-beta with population 90 and elite 30 (table 6.41),
# 1 run x 20,000 steps per genome (the thesis: 2 x 200,000), 50 generations
# (the thesis: 5,300), every run through swarm_floor (`engine: inprocess`: the
# same records as real runs; evolve_integration_test and the record's
# evolution section compare the two). Added on 2026-12-24, once the in-process
# engine made 4,500 runs of 20 robots fit a session. The same rules as
# evolve.yaml: whether the best and the mean fitness rise over the
# generations (the thesis: they do not) and whether the gene count falls.
# What it cannot show: the thesis's two epochs over thousands of generations,
# and fig. 6.43's differentiation (generation 523).
# Run: swarm evolve deploy/experiments/evolution/evolve_p90.yaml --out runs/evolution_p90
base: ../../scenarios/evolution.yaml
population: 90
elite: 30
offspring: roulette
crossover_rate: 0.7
mutation_rate: 0.01
genome_length: 200
generations: 50
runs_per_genome: 1
steps_per_run: 20000
seed: 1
jobs: 2
robots: 20
fitness_samples: 2
set: [sample_interval=2000]
engine: inprocess
