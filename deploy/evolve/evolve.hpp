// `swarm evolve`: the genetic algorithm of the evolution-beta-algorithm
// (robot_agent/README.md "The algorithms", thesis ch. 6.3.2, table 6.41). Every genome is tested by real
// `swarm run` processes (lockstep), or by `swarm_floor` with `engine: inprocess` (the same records);
// its fitness comes from their metrics.csv.
//
// The GA core (configuration, fitness, selection, crossover, mutation, the
// per-generation statistics, the population file) is pure and unit-tested
// (tests/unit/scenario/evolve_test.cpp); evolve() is the process part.
//
// Choices where the thesis is silent or loose, each [chosen]:
// - fitness of one run (thesis: fit = s_mean x E, sigma_i = s_i / sum s,
//   E = -sum sigma_i log sigma_i): s_i = axial_ratio x largest / robots of
//   the last `fitness_samples` (10) metrics rows of the run [chosen: window =
//   the last 10 samples; with the base scenario's sample_interval 5000 and
//   200,000 steps that is the last 45,000 steps, the run's final quarter]; the
//   factor largest / robots is how "disconnected robots do not contribute and
//   the ratio is reduced" (thesis) is read [chosen]; an empty field counts 0;
//   E uses the natural logarithm, 0 log 0 = 0, all-zero samples give 0
//   [chosen]. A constant sequence of N samples thus has E = ln N: stability
//   is rewarded, as the thesis intends;
// - a genome's fitness is the mean over all its runs, those of earlier
//   generations included (thesis); survivors are tested again every generation;
// - a failed run (exit 1, or no usable metrics.csv) counts fitness 0 [chosen];
// - ranking by fitness, ties kept in population order (stable); the best
//   `elite` survive unchanged; the `population - elite` offspring each get two
//   parents from the elite, drawn with probability proportional to fitness
//   ("roulette", the thesis's "tournament wheel"; all zero: uniform) or
//   uniformly ("uniform") [key offspring];
// - crossover (probability crossover_rate, else a copy of the first parent):
//   one cut point in each parent drawn independently, the child is the first
//   parent's head joined to the second parent's tail, so genome lengths may
//   drift (thesis: "splitting both genomes and joining two pieces") [chosen];
//   the child's length is capped at 100000 bases (the scenario's limit) and
//   is at least 1;
// - mutation: each base, with probability mutation_rate, becomes a uniform
//   integer 0..100 (thesis);
// - an offspring is a new genome, born in its generation, even if equal to a
//   parent [chosen];
// - persistence (thesis ch. 6.3.3): current generation minus the generation
//   in which the genome first appeared; generations.csv has the population's
//   mean (`persistence`) and the best genome's (`best_persistence`);
// - random streams: the initial population from derive_seed(seed, 100), the
//   breeding of generation G from derive_seed(seed, 101, G), the run seed of
//   genome I, run R of generation G from derive_seed(derive_seed(seed, 102, G),
//   I + 1, R) mod 2^62. Generations are numbered from 1, genomes and runs
//   from 0.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace swarm::evolve {

/// EVOLVE.yaml, validated. Errors are scenario::ScenarioError (one line:
/// file, key, value).
struct Config {
  std::string base;                    ///< base scenario, resolved path
  int population = 90;                 ///< P (thesis table 6.41)
  int elite = 30;                      ///< B
  std::string offspring = "roulette";  ///< parents from the elite: roulette | uniform
  double crossover_rate = 0.7;         ///< [chosen]
  double mutation_rate = 0.01;         ///< per base [chosen]
  int genome_length = 200;             ///< bases of an initial random genome [chosen]
  int generations = 100;               ///< G (thesis: 10000) [chosen]
  int runs_per_genome = 2;             ///< N_r
  int64_t steps_per_run = 200000;
  uint64_t seed = 1;
  int jobs = 1;                        ///< swarm runs at once
  std::optional<int> robots;           ///< default: the base scenario's
  int fitness_samples = 10;            ///< window: the last rows of metrics.csv [chosen]
  std::vector<std::string> set;        ///< extra "key=value" for every run (swarm run --set)
  /// processes: every run a real `swarm run`; inprocess: `swarm_floor` (the same cores in one
  /// process, byte-identical records: evolve_integration_test compares the two engines' evolutions).
  std::string engine = "processes";
};

/// Parses EVOLVE.yaml text; `origin` names it in errors; a relative `base` is
/// looked up beside the file (`file_dir`), then in the working folder.
Config parse_config(const std::string& yaml_text, const std::string& origin, const std::string& file_dir);
/// Reads and parses a file.
Config load_config(const std::string& path);
/// The configuration as JSON text (one object), for DIR/evolve.json.
std::string config_json(const Config& c);
/// The first key (other than generations, jobs and engine) whose value differs, or "".
std::string config_mismatch(const Config& stored, const Config& now);
Config config_from_json(const std::string& text);

/// A small deterministic generator (splitmix64).
class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed) {}
  uint64_t next();
  double uniform();             ///< [0, 1)
  int integer(int lo, int hi);  ///< [lo, hi]

 private:
  uint64_t s_;
};

struct Individual {
  std::vector<int> genome;
  int born = 1;             ///< generation of first appearance
  double fitness_sum = 0.0; ///< over every run so far
  int runs = 0;
  double fitness() const { return runs > 0 ? fitness_sum / runs : 0.0; }
};
using Population = std::vector<Individual>;

/// Shannon entropy (natural log) of the samples normalised to sum 1; 0 when
/// the sum is not positive.
double entropy(const std::vector<double>& samples);
/// fit = mean x entropy.
double fitness(const std::vector<double>& samples);
/// The samples of a run from its metrics.csv text: the last `window` rows'
/// axial_ratio x largest / robots. Throws std::runtime_error when a column is missing.
std::vector<double> samples_from_metrics(const std::string& csv_text, int window);
/// fitness(samples_from_metrics(...)).
double run_fitness(const std::string& csv_text, int window);

Population initial_population(const Config& c);
/// Indices by fitness, best first; ties in population order.
std::vector<std::size_t> ranking(const Population& p);
/// One parent's index in `elite` (roulette: proportional to fitness).
std::size_t pick_parent(const Population& elite, const std::string& rule, Rng& rng);
std::vector<int> crossover(const std::vector<int>& a, const std::vector<int>& b, double rate, Rng& rng);
void mutate(std::vector<int>& genome, double rate, Rng& rng);
/// The population of generation `next_gen` from the evaluated previous one:
/// the elite first (best first, their runs kept), then the offspring.
Population next_generation(const Population& evaluated, const Config& c, int next_gen);

/// Seed of one swarm run.
uint64_t run_seed(uint64_t ga_seed, int generation, int genome, int run);
/// "[a,b,...]" (a YAML flow list).
std::string genome_text(const std::vector<int>& genome);

struct Stats {
  int generation = 0;
  double best = 0.0, mean = 0.0, sd = 0.0;  ///< fitness; sd divides by n
  double mean_genes = 0.0;
  int best_genes = 0;
  double persistence = 0.0;
  int best_persistence = 0;
  std::vector<int> best_genome;
};
/// Statistics of an evaluated generation; genes are counted with evo::parse.
Stats statistics(const Population& p, int generation, const scenario::Evolution& e);
std::string csv_header();  ///< with a newline
std::string csv_row(const Stats& s);  ///< with a newline

/// DIR/population-G.json text, and back (throws std::runtime_error).
std::string population_json(const Population& p, int generation);
Population population_from_json(const std::string& text, int& generation);

struct Options {
  std::string config;                ///< EVOLVE.yaml
  std::optional<std::string> out;    ///< DIR
  std::optional<int> jobs;           ///< overrides the file's jobs
  std::optional<std::string> engine; ///< overrides the file's engine
  bool resume = false;
  std::string swarm_exe;             ///< the launcher to run (tool_dir() + "/swarm")
};

/// Runs the GA. Returns 0 done, 1 failed, 2 bad input, 130 interrupted.
int evolve(const Options& opt);

}  // namespace swarm::evolve
