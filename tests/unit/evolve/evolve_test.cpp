// Unit tests of swarm evolve's GA core (deploy/evolve/evolve.hpp): no processes.
#include "evolve/evolve.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace swarm::evolve {
namespace {

namespace fs = std::filesystem;

/// A folder with a base scenario, for parse_config.
std::string base_dir() {
  const fs::path d = fs::temp_directory_path() / ("evolve-unit-" + std::to_string(getpid()));
  fs::create_directories(d);
  std::ofstream(d / "base.yaml") << "algorithm: evolution\nrobots: 10\n";
  return d.string();
}

Config config(const std::string& text) { return parse_config(text, "E.yaml", base_dir()); }

std::string error_of(const std::string& text) {
  try {
    config(text);
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(EvolveConfig, DefaultsAreTheThesisTable) {
  const auto c = config("base: base.yaml\n");
  EXPECT_EQ(c.population, 90);
  EXPECT_EQ(c.elite, 30);
  EXPECT_EQ(c.runs_per_genome, 2);
  EXPECT_EQ(c.steps_per_run, 200000);
  EXPECT_EQ(c.jobs, 1);
  EXPECT_FALSE(c.robots);
  EXPECT_EQ(c.offspring, "roulette");
  EXPECT_TRUE(fs::path(c.base).is_absolute());
  EXPECT_EQ(fs::path(c.base).filename(), "base.yaml");
}

TEST(EvolveConfig, ReadsEveryKey) {
  const auto c = config(
      "base: base.yaml\npopulation: 4\nelite: 2\noffspring: uniform\ncrossover_rate: 0.5\nmutation_rate: 0.1\n"
      "genome_length: 30\ngenerations: 3\nruns_per_genome: 1\nsteps_per_run: 3000\nseed: 9\njobs: 2\nrobots: 10\n"
      "fitness_samples: 4\nset: [sample_interval=500]\n");
  EXPECT_EQ(c.population, 4);
  EXPECT_EQ(c.elite, 2);
  EXPECT_EQ(c.offspring, "uniform");
  EXPECT_DOUBLE_EQ(c.crossover_rate, 0.5);
  EXPECT_DOUBLE_EQ(c.mutation_rate, 0.1);
  EXPECT_EQ(c.genome_length, 30);
  EXPECT_EQ(c.generations, 3);
  EXPECT_EQ(c.runs_per_genome, 1);
  EXPECT_EQ(c.steps_per_run, 3000);
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.jobs, 2);
  EXPECT_EQ(c.robots.value_or(0), 10);
  EXPECT_EQ(c.fitness_samples, 4);
  EXPECT_EQ(c.set, std::vector<std::string>{"sample_interval=500"});
  // The JSON record gives the same configuration back.
  const auto back = config_from_json(config_json(c));
  EXPECT_EQ(config_mismatch(back, c), "");
  auto other = c;
  other.generations = 7;
  other.jobs = 1;
  EXPECT_EQ(config_mismatch(other, c), "") << "generations and jobs may change on resume";
  other.seed = 10;
  EXPECT_EQ(config_mismatch(other, c), "seed");
}

TEST(EvolveConfig, ErrorsNameFileKeyAndValue) {
  EXPECT_EQ(error_of("base: base.yaml\npopulaton: 4\n"), "E.yaml: key 'populaton': value '4': unknown key");
  EXPECT_EQ(error_of("base: base.yaml\npopulation: 1\n"), "E.yaml: key 'population': value '1': out of range [2, 100000]");
  EXPECT_EQ(error_of("base: base.yaml\npopulation: 4\nelite: 4\n"),
            "E.yaml: key 'elite': value '4': must be below population (4)");
  EXPECT_EQ(error_of("base: base.yaml\nmutation_rate: x\n"), "E.yaml: key 'mutation_rate': value 'x': expected a number");
  EXPECT_EQ(error_of("base: base.yaml\noffspring: best\n"),
            "E.yaml: key 'offspring': value 'best': expected roulette or uniform");
  EXPECT_EQ(error_of("base: nowhere.yaml\n"),
            "E.yaml: key 'base': value 'nowhere.yaml': no such scenario file (beside the file or in the working folder)");
  EXPECT_EQ(error_of("base: base.yaml\nset: ['evolution.genome=[1]']\n"),
            "E.yaml: key 'set[0]': value 'evolution.genome=[1]': set by the GA itself (use its own key)");
  EXPECT_EQ(error_of("base: base.yaml\njobs: 0\n"), "E.yaml: key 'jobs': value '0': out of range [1, 256]");
  for (const auto& msg : {error_of("base: base.yaml\nrobots: [1]\n"), error_of("- 1\n")}) {
    EXPECT_NE(msg.find("E.yaml: key '"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(EvolveFitness, MeanTimesEntropy) {
  EXPECT_DOUBLE_EQ(entropy({}), 0.0);
  EXPECT_DOUBLE_EQ(entropy({0, 0}), 0.0);
  EXPECT_NEAR(entropy({1, 1, 1, 1}), std::log(4.0), 1e-12);
  EXPECT_NEAR(entropy({5, 0, 0}), 0.0, 1e-12);
  EXPECT_NEAR(entropy({1, 3}), -(0.25 * std::log(0.25) + 0.75 * std::log(0.75)), 1e-12);
  // A steady shape beats a fluctuating one of the same mean.
  EXPECT_NEAR(fitness({2, 2, 2, 2}), 2.0 * std::log(4.0), 1e-12);
  EXPECT_GT(fitness({2, 2, 2, 2}), fitness({0.5, 3.5, 0.5, 3.5}));
  EXPECT_DOUBLE_EQ(fitness({}), 0.0);
}

TEST(EvolveFitness, SamplesAreTheLastRowsOfMetrics) {
  const std::string csv =
      "step,robots,alive,largest,axial_ratio,stop\n"
      "0,10,10,10,1.5,0\n"
      "500,10,10,10,2,0\n"
      "1000,10,10,5,4,0\n"
      "1500,10,10,10,,0\n";
  const auto s = samples_from_metrics(csv, 3);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0], 2.0);
  EXPECT_DOUBLE_EQ(s[1], 2.0) << "4 x 5/10: disconnected robots reduce the ratio";
  EXPECT_DOUBLE_EQ(s[2], 0.0) << "an empty field counts 0";
  EXPECT_EQ(samples_from_metrics(csv, 100).size(), 4u);
  EXPECT_DOUBLE_EQ(run_fitness(csv, 2), fitness({2.0, 0.0}));
  EXPECT_THROW(samples_from_metrics("step,robots\n0,1\n", 3), std::runtime_error);
  EXPECT_THROW(samples_from_metrics("", 3), std::runtime_error);
}

Config small() {
  Config c;
  c.population = 6;
  c.elite = 2;
  c.genome_length = 40;
  c.seed = 5;
  return c;
}

TEST(EvolveGa, InitialPopulationIsSeededAndInRange) {
  const auto a = initial_population(small());
  const auto b = initial_population(small());
  ASSERT_EQ(a.size(), 6u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].genome, b[i].genome);
    EXPECT_EQ(a[i].genome.size(), 40u);
    EXPECT_EQ(a[i].born, 1);
    for (int v : a[i].genome) EXPECT_TRUE(v >= 0 && v <= 100);
  }
  EXPECT_NE(a[0].genome, a[1].genome);
  auto c = small();
  c.seed = 6;
  EXPECT_NE(initial_population(c)[0].genome, a[0].genome);
}

TEST(EvolveGa, RankingIsStableBestFirst) {
  Population p(4);
  const double f[] = {1.0, 3.0, 1.0, 2.0};
  for (std::size_t i = 0; i < 4; ++i) {
    p[i].fitness_sum = f[i] * 2;
    p[i].runs = 2;
  }
  EXPECT_EQ(ranking(p), (std::vector<std::size_t>{1, 3, 0, 2}));
}

TEST(EvolveGa, RouletteIsProportionalToFitness) {
  Population elite(3);
  elite[0].fitness_sum = 1;
  elite[0].runs = 1;
  elite[1].fitness_sum = 3;
  elite[1].runs = 1;
  elite[2].runs = 1;  // fitness 0: never picked
  Rng rng(1);
  std::map<std::size_t, int> n;
  for (int i = 0; i < 40000; ++i) ++n[pick_parent(elite, "roulette", rng)];
  EXPECT_EQ(n[2], 0);
  EXPECT_NEAR(n[1] / 40000.0, 0.75, 0.02);
  // All zero: uniform.
  for (auto& e : elite) e.fitness_sum = 0;
  n.clear();
  for (int i = 0; i < 30000; ++i) ++n[pick_parent(elite, "roulette", rng)];
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(n[k] / 30000.0, 1.0 / 3, 0.02);
  n.clear();
  elite[0].fitness_sum = 100;
  for (int i = 0; i < 30000; ++i) ++n[pick_parent(elite, "uniform", rng)];
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(n[k] / 30000.0, 1.0 / 3, 0.02);
}

TEST(EvolveGa, CrossoverJoinsAHeadAndATail) {
  const std::vector<int> a(20, 1), b(30, 2);
  Rng rng(3);
  EXPECT_EQ(crossover(a, b, 0.0, rng), a) << "no crossover: a copy of the first parent";
  bool mixed = false;
  for (int t = 0; t < 200; ++t) {
    const auto c = crossover(a, b, 1.0, rng);
    ASSERT_FALSE(c.empty());
    // 1...1 2...2: a head of a, then a tail of b.
    std::size_t i = 0;
    while (i < c.size() && c[i] == 1) ++i;
    for (std::size_t j = i; j < c.size(); ++j) ASSERT_EQ(c[j], 2);
    EXPECT_LE(i, a.size());
    EXPECT_LE(c.size() - i, b.size());
    mixed = mixed || (i > 0 && i < c.size());
  }
  EXPECT_TRUE(mixed);
}

TEST(EvolveGa, MutationReplacesBasesAtItsRate) {
  Rng rng(4);
  std::vector<int> g(100000, 200);  // 200: not a base value, so every replacement shows
  mutate(g, 0.1, rng);
  int changed = 0;
  for (int v : g) {
    if (v != 200) {
      ++changed;
      EXPECT_TRUE(v >= 0 && v <= 100);
    }
  }
  EXPECT_NEAR(changed / 100000.0, 0.1, 0.005);
  std::vector<int> h(50, 7);
  mutate(h, 0.0, rng);
  EXPECT_EQ(h, std::vector<int>(50, 7));
}

TEST(EvolveGa, NextGenerationKeepsTheEliteAndBreedsTheRest) {
  const auto c = small();
  auto p = initial_population(c);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i].fitness_sum = static_cast<double>(i);
    p[i].runs = 1;
  }
  const auto n = next_generation(p, c, 2);
  ASSERT_EQ(n.size(), 6u);
  EXPECT_EQ(n[0].genome, p[5].genome);
  EXPECT_EQ(n[1].genome, p[4].genome);
  EXPECT_EQ(n[0].runs, 1) << "survivors keep their runs";
  EXPECT_EQ(n[0].born, 1);
  for (std::size_t i = 2; i < n.size(); ++i) {
    EXPECT_EQ(n[i].born, 2);
    EXPECT_EQ(n[i].runs, 0);
  }
  // Deterministic: same input, same generation number, same result.
  const auto again = next_generation(p, c, 2);
  for (std::size_t i = 0; i < n.size(); ++i) EXPECT_EQ(n[i].genome, again[i].genome);
}

TEST(EvolveGa, RunSeedsAreDistinctAndInRange) {
  std::map<uint64_t, int> seen;
  for (int g = 1; g <= 3; ++g) {
    for (int i = 0; i < 10; ++i) {
      for (int r = 0; r < 2; ++r) {
        const auto s = run_seed(7, g, i, r);
        EXPECT_LT(s, uint64_t{1} << 62);
        ++seen[s];
        EXPECT_EQ(s, run_seed(7, g, i, r));
      }
    }
  }
  EXPECT_EQ(seen.size(), 60u);
  EXPECT_EQ(genome_text({1, 20, 3}), "[1,20,3]");
}

TEST(EvolveRecords, StatisticsAndRows) {
  scenario::Evolution e = scenario::defaults().evolution;  // promoter_threshold 10, genes of 11 bases
  Population p(2);
  p[0].genome = {0, 1, 1, 2, 1, 0, 100, 0, 100, 6, 50, 50, 50};  // one gene
  p[0].born = 1;
  p[0].fitness_sum = 6;
  p[0].runs = 2;  // 3
  p[1].genome = std::vector<int>(30, 50);  // no gene
  p[1].born = 3;
  p[1].fitness_sum = 1;
  p[1].runs = 1;  // 1
  const auto s = statistics(p, 3, e);
  EXPECT_EQ(s.generation, 3);
  EXPECT_DOUBLE_EQ(s.best, 3.0);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);
  EXPECT_DOUBLE_EQ(s.mean_genes, 0.5);
  EXPECT_EQ(s.best_genes, 1);
  EXPECT_DOUBLE_EQ(s.persistence, 1.0);
  EXPECT_EQ(s.best_persistence, 2);
  EXPECT_EQ(s.best_genome, p[0].genome);
  EXPECT_EQ(csv_header(), "generation,best,mean,sd,mean_genes,best_genes,persistence,best_persistence,best_genome\n");
  EXPECT_EQ(csv_row(s), "3,3,2,1,0.5,1,1,2,\"[0,1,1,2,1,0,100,0,100,6,50,50,50]\"\n");
}

TEST(EvolveRecords, PopulationFileRoundTrip) {
  auto p = initial_population(small());
  p[0].fitness_sum = 0.1 + 0.2;
  p[0].runs = 3;
  p[1].born = 4;
  int g = 0;
  const auto back = population_from_json(population_json(p, 7), g);
  EXPECT_EQ(g, 7);
  ASSERT_EQ(back.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(back[i].genome, p[i].genome);
    EXPECT_EQ(back[i].born, p[i].born);
    EXPECT_EQ(back[i].fitness_sum, p[i].fitness_sum) << "exact: resumed fitnesses equal uninterrupted ones";
    EXPECT_EQ(back[i].runs, p[i].runs);
  }
  EXPECT_THROW(population_from_json("{\"generation\": 1}", g), std::runtime_error);
}

}  // namespace
}  // namespace swarm::evolve
