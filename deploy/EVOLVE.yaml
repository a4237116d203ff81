# An example for `swarm evolve deploy/EVOLVE.yaml [--out DIR] [--jobs J] [--engine E] [--resume]`:
# the genetic algorithm of the evolution-beta algorithm (thesis ch. 6.3) over
# real lockstep `swarm run`s. Every key is optional; the default is on the right
# where this example differs (deploy/launcher/evolve.hpp has them all and the
# [chosen] ones). This one is small enough for an afternoon on two cores
# (20 genomes x 2 runs x 50,000 steps per generation); the thesis's own
# figures are population 90, elite 30, 2 runs of 200,000 steps per genome.
base: scenarios/evolution.yaml  # the scenario every run starts from (beside this file, then the working folder)
population: 20          # genomes per generation (default 90)
elite: 6                # the best kept unchanged and used as parents (default 30)
offspring: roulette     # parents drawn from the elite: roulette (by fitness) | uniform
crossover_rate: 0.7     # one-point crossover of the two parents
mutation_rate: 0.01     # per base: replaced by a uniform integer 0..100
genome_length: 200      # bases of an initial random genome
generations: 10         # default 100
runs_per_genome: 2      # runs per genome per generation, seeds drawn from `seed`
steps_per_run: 50000    # default 200,000
seed: 1                 # the GA's own seed: initial genomes, parents, crossover, mutation, run seeds
jobs: 2                 # swarm runs at once (--jobs overrides it)
robots: 20              # default: the base scenario's
fitness_samples: 10     # fitness: mean axial ratio over the last 10 metrics rows x entropy
set: [sample_interval=5000]  # extra --set for every run (not seed, steps, robots, mode or the genome)
engine: processes       # processes (real swarm runs) | inprocess (swarm_floor: same records, cheaper); --engine overrides it
