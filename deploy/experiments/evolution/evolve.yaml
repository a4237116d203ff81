# Thesis figure 6.42 (ch. 6.3.3), reduced: the genetic algorithm of the
# evolution-beta algorithm. The thesis: population 90, elite 30, 2 runs x
# 200,000 steps per genome, 10,000 generations planned, 5,300 run: "despite a
# large number of generations (5300), the fitness does not increase"; the
# number of genes of the population goes from a plateau near 40 to one near 20
# and the mean persistence from about 100 down to 25 (table 6.41, fig. 6.42).
# Here, for one afternoon on two cores: population 12, elite 4, 1 run x
# 20,000 steps per genome, 30 generations (360 real lockstep `swarm run`s of
# 20 robots). What this scale can show: whether the best and the mean fitness
# rise over the generations (the thesis: they do not), and how fast the
# population's gene count and persistence move. What it cannot: the thesis's
# two epochs over thousands of generations, and the differentiation of fig.
# 6.43 (generation 523).
# Run: swarm evolve deploy/experiments/evolution/evolve.yaml --out runs/evolution
base: ../../scenarios/evolution.yaml
population: 12
elite: 4
offspring: roulette
crossover_rate: 0.7
mutation_rate: 0.01
genome_length: 200
generations: 30
runs_per_genome: 1
steps_per_run: 20000
seed: 1
jobs: 2
robots: 20
fitness_samples: 2
set: [sample_interval=2000]
