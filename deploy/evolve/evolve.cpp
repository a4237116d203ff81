#include "evolve/evolve.hpp"
#include "common/run_folder.hpp"
#include "common/csv.hpp"
#include "common/text_file.hpp"
#include "scenario/yaml_text.hpp"
#include "scenario/yaml_input.hpp"
#include "scenario/yaml_read.hpp"

#include <signal.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include "common/exit_codes.hpp"
#include "common/genome.hpp"
#include "process/children.hpp"

namespace swarm::evolve {
namespace {

namespace fs = std::filesystem;
using scenario::ScenarioError;

constexpr std::size_t kMaxGenome = 100000;  // the scenario's limit on evolution.genome
constexpr uint64_t kInitialPurpose = 100, kBreedPurpose = 101, kRunPurpose = 102;

/// The checked reader of scenario files, with values cut short in error lines: genomes are long.
class Reader : public scenario::FieldReader {
 public:
  explicit Reader(std::string origin) : FieldReader(std::move(origin), 80) {}
};

/// The scenario's one-line form of a value, cut short as the Reader's.
std::string describe(const YAML::Node& n) {
  std::string out = scenario::describe(n);
  if (out.size() > 80) out = out.substr(0, 77) + "...";
  return out;
}

/// A row of metrics.csv.
std::vector<std::string> split(const std::string& line) { return csv::split_row(line); }

double field(const std::vector<std::string>& row, int col) {
  if (col < 0 || static_cast<std::size_t>(col) >= row.size() || row[static_cast<std::size_t>(col)].empty()) return 0.0;
  try {
    const double v = std::stod(row[static_cast<std::size_t>(col)]);
    return std::isfinite(v) ? v : 0.0;
  } catch (const std::exception&) {
    return 0.0;
  }
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

// ---------------------------------------------------------------- configuration

Config parse_config(const std::string& yaml_text, const std::string& origin, const std::string& file_dir) {
  Reader r(origin);
  YAML::Node root = scenario::parse_yaml(yaml_text, origin);
  Config c;
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) r.fail("", root, "expected a map of keys");
  static const std::set<std::string> known = {"base", "population", "elite", "offspring", "crossover_rate",
                                              "mutation_rate", "genome_length", "generations", "runs_per_genome",
                                              "steps_per_run", "seed", "jobs", "robots", "fitness_samples", "set",
                                              "engine"};
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : describe(kv.first);
    if (!known.count(key)) r.fail(key, kv.second, "unknown key");
  }
  std::string base = "deploy/scenarios/evolution.yaml";
  if (auto n = root["base"]) base = r.text("base", n);
  if (auto n = root["population"]) c.population = static_cast<int>(r.integer("population", n, 2, 100000));
  if (auto n = root["elite"]) c.elite = static_cast<int>(r.integer("elite", n, 1, 100000));
  if (auto n = root["offspring"]) {
    c.offspring = r.text("offspring", n);
    if (c.offspring != "roulette" && c.offspring != "uniform") r.fail("offspring", n, "expected roulette or uniform");
  }
  if (auto n = root["crossover_rate"]) c.crossover_rate = r.real("crossover_rate", n, 0.0, 1.0);
  if (auto n = root["mutation_rate"]) c.mutation_rate = r.real("mutation_rate", n, 0.0, 1.0);
  if (auto n = root["genome_length"]) {
    c.genome_length = static_cast<int>(r.integer("genome_length", n, 11, static_cast<int64_t>(kMaxGenome)));
  }
  if (auto n = root["generations"]) c.generations = static_cast<int>(r.integer("generations", n, 1, 100000000));
  if (auto n = root["runs_per_genome"]) c.runs_per_genome = static_cast<int>(r.integer("runs_per_genome", n, 1, 1000));
  if (auto n = root["steps_per_run"]) c.steps_per_run = r.integer("steps_per_run", n, 1, int64_t{1} << 40);
  if (auto n = root["seed"]) c.seed = static_cast<uint64_t>(r.integer("seed", n, 0, int64_t{1} << 62));
  if (auto n = root["jobs"]) c.jobs = static_cast<int>(r.integer("jobs", n, 1, 256));
  if (auto n = root["robots"]) {
    constexpr auto robots = scenario::key_spec("robots");  // the scenario key's bounds
    c.robots = static_cast<int>(
        r.integer("robots", n, static_cast<int64_t>(robots.lo), static_cast<int64_t>(robots.hi)));
  }
  if (auto n = root["engine"]) {
    c.engine = r.text("engine", n);
    if (c.engine != "processes" && c.engine != "inprocess") r.fail("engine", n, "expected processes or inprocess");
  }
  if (auto n = root["fitness_samples"]) c.fitness_samples = static_cast<int>(r.integer("fitness_samples", n, 1, 1000000));
  if (auto n = root["set"]) {
    if (!n.IsSequence()) r.fail("set", n, "expected a list of key=value strings");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string k = "set[" + std::to_string(i) + "]";
      const std::string a = r.text(k, n[i]);
      const auto eq = a.find('=');
      if (eq == std::string::npos || eq == 0) r.fail(k, n[i], "expected key=value");
      const std::string key = a.substr(0, eq);
      if (key == "evolution.genome" || key == "seed" || key == "steps" || key == "robots" || key == "mode") {
        r.fail(k, n[i], "set by the GA itself (use its own key)");
      }
      c.set.push_back(a);
    }
  }
  if (c.elite >= c.population) r.fail("elite", std::to_string(c.elite), "must be below population (" + std::to_string(c.population) + ")");
  // The base scenario: beside the EVOLVE file first, then the working folder.
  fs::path b(base);
  if (b.is_relative()) {
    const fs::path beside = fs::path(file_dir.empty() ? "." : file_dir) / b;
    b = fs::exists(beside) ? beside : b;
  }
  if (!fs::is_regular_file(b)) r.fail("base", base, "no such scenario file (beside the file or in the working folder)");
  c.base = fs::absolute(b).lexically_normal().string();
  return c;
}

Config load_config(const std::string& path) {
  return parse_config(scenario::read_input_file(path, "config"), path, fs::path(path).parent_path().string());
}

std::string config_json(const Config& c) {
  nlohmann::json j;
  j["base"] = c.base;
  j["population"] = c.population;
  j["elite"] = c.elite;
  j["offspring"] = c.offspring;
  j["crossover_rate"] = c.crossover_rate;
  j["mutation_rate"] = c.mutation_rate;
  j["genome_length"] = c.genome_length;
  j["generations"] = c.generations;
  j["runs_per_genome"] = c.runs_per_genome;
  j["steps_per_run"] = c.steps_per_run;
  j["seed"] = c.seed;
  j["jobs"] = c.jobs;
  j["robots"] = c.robots ? nlohmann::json(*c.robots) : nlohmann::json(nullptr);
  j["fitness_samples"] = c.fitness_samples;
  j["set"] = c.set;
  j["engine"] = c.engine;
  return j.dump(2) + "\n";
}

Config config_from_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  Config c;
  c.base = j.at("base").get<std::string>();
  c.population = j.at("population").get<int>();
  c.elite = j.at("elite").get<int>();
  c.offspring = j.at("offspring").get<std::string>();
  c.crossover_rate = j.at("crossover_rate").get<double>();
  c.mutation_rate = j.at("mutation_rate").get<double>();
  c.genome_length = j.at("genome_length").get<int>();
  c.generations = j.at("generations").get<int>();
  c.runs_per_genome = j.at("runs_per_genome").get<int>();
  c.steps_per_run = j.at("steps_per_run").get<int64_t>();
  c.seed = j.at("seed").get<uint64_t>();
  c.jobs = j.at("jobs").get<int>();
  if (!j.at("robots").is_null()) c.robots = j.at("robots").get<int>();
  c.fitness_samples = j.at("fitness_samples").get<int>();
  c.set = j.at("set").get<std::vector<std::string>>();
  c.engine = j.value("engine", std::string("processes"));
  return c;
}

std::string config_mismatch(const Config& a, const Config& b) {
  if (a.base != b.base) return "base";
  if (a.population != b.population) return "population";
  if (a.elite != b.elite) return "elite";
  if (a.offspring != b.offspring) return "offspring";
  if (a.crossover_rate != b.crossover_rate) return "crossover_rate";
  if (a.mutation_rate != b.mutation_rate) return "mutation_rate";
  if (a.genome_length != b.genome_length) return "genome_length";
  if (a.runs_per_genome != b.runs_per_genome) return "runs_per_genome";
  if (a.steps_per_run != b.steps_per_run) return "steps_per_run";
  if (a.seed != b.seed) return "seed";
  if (a.robots != b.robots) return "robots";
  if (a.fitness_samples != b.fitness_samples) return "fitness_samples";
  if (a.set != b.set) return "set";
  return "";
}

// ---------------------------------------------------------------- random numbers

uint64_t Rng::next() {
  uint64_t x = (s_ += 0x9e3779b97f4a7c15ULL);
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

int Rng::integer(int lo, int hi) {
  const uint64_t span = static_cast<uint64_t>(static_cast<int64_t>(hi) - lo + 1);
  return static_cast<int>(lo + static_cast<int64_t>(next() % span));
}

// ---------------------------------------------------------------- fitness

double entropy(const std::vector<double>& samples) {
  double sum = 0.0;
  for (double v : samples) sum += v > 0.0 ? v : 0.0;
  if (!(sum > 0.0)) return 0.0;
  double e = 0.0;
  for (double v : samples) {
    if (!(v > 0.0)) continue;
    const double p = v / sum;
    e -= p * std::log(p);
  }
  return e;
}

double fitness(const std::vector<double>& samples) {
  if (samples.empty()) return 0.0;
  double mean = 0.0;
  for (double v : samples) mean += v;
  mean /= static_cast<double>(samples.size());
  return mean * entropy(samples);
}

std::vector<double> samples_from_metrics(const std::string& csv_text, int window) {
  std::istringstream in(csv_text);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("metrics.csv is empty");
  const auto header = split(line);
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error("metrics.csv has no column " + name);
    return static_cast<int>(it - header.begin());
  };
  const int axial = col("axial_ratio"), largest = col("largest"), robots = col("robots");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    if (!line.empty() && line != "\r") rows.push_back(split(line));
  }
  const std::size_t from = rows.size() > static_cast<std::size_t>(window) ? rows.size() - static_cast<std::size_t>(window) : 0;
  std::vector<double> out;
  for (std::size_t i = from; i < rows.size(); ++i) {
    const double n = field(rows[i], robots);
    out.push_back(n > 0.0 ? field(rows[i], axial) * field(rows[i], largest) / n : 0.0);
  }
  return out;
}

double run_fitness(const std::string& csv_text, int window) { return fitness(samples_from_metrics(csv_text, window)); }

// ---------------------------------------------------------------- the GA

Population initial_population(const Config& c) {
  Rng rng(scenario::derive_seed(c.seed, kInitialPurpose));
  Population p(static_cast<std::size_t>(c.population));
  for (auto& ind : p) {
    ind.genome.resize(static_cast<std::size_t>(c.genome_length));
    for (int& b : ind.genome) b = rng.integer(0, 100);
    ind.born = 1;
  }
  return p;
}

std::vector<std::size_t> ranking(const Population& p) {
  std::vector<std::size_t> idx(p.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return p[a].fitness() > p[b].fitness(); });
  return idx;
}

std::size_t pick_parent(const Population& elite, const std::string& rule, Rng& rng) {
  const int n = static_cast<int>(elite.size());
  if (rule == "roulette") {
    double total = 0.0;
    for (const auto& e : elite) total += std::max(0.0, e.fitness());
    if (total > 0.0) {
      const double x = rng.uniform() * total;
      double acc = 0.0;
      std::size_t last = 0;
      for (std::size_t i = 0; i < elite.size(); ++i) {
        const double f = std::max(0.0, elite[i].fitness());
        if (f <= 0.0) continue;
        last = i;
        acc += f;
        if (x < acc) return i;
      }
      return last;
    }
  }
  return static_cast<std::size_t>(rng.integer(0, n - 1));
}

std::vector<int> crossover(const std::vector<int>& a, const std::vector<int>& b, double rate, Rng& rng) {
  if (!(rng.uniform() < rate)) return a;
  const auto ca = static_cast<std::size_t>(rng.integer(0, static_cast<int>(a.size())));
  const auto cb = static_cast<std::size_t>(rng.integer(0, static_cast<int>(b.size())));
  std::vector<int> child(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(ca));
  child.insert(child.end(), b.begin() + static_cast<std::ptrdiff_t>(cb), b.end());
  if (child.size() > kMaxGenome) child.resize(kMaxGenome);
  if (child.empty()) child.push_back(a.empty() ? rng.integer(0, 100) : a.front());
  return child;
}

void mutate(std::vector<int>& genome, double rate, Rng& rng) {
  for (int& b : genome) {
    if (rng.uniform() < rate) b = rng.integer(0, 100);
  }
}

Population next_generation(const Population& evaluated, const Config& c, int next_gen) {
  Rng rng(scenario::derive_seed(c.seed, kBreedPurpose, static_cast<uint64_t>(next_gen)));
  const auto order = ranking(evaluated);
  const std::size_t b = std::min(static_cast<std::size_t>(c.elite), evaluated.size());
  Population elite;
  for (std::size_t i = 0; i < b; ++i) elite.push_back(evaluated[order[i]]);
  Population next = elite;
  while (next.size() < static_cast<std::size_t>(c.population)) {
    const auto pa = pick_parent(elite, c.offspring, rng);
    const auto pb = pick_parent(elite, c.offspring, rng);
    Individual child;
    child.genome = crossover(elite[pa].genome, elite[pb].genome, c.crossover_rate, rng);
    mutate(child.genome, c.mutation_rate, rng);
    child.born = next_gen;
    next.push_back(std::move(child));
  }
  return next;
}

uint64_t run_seed(uint64_t ga_seed, int generation, int genome, int run) {
  const uint64_t g = scenario::derive_seed(ga_seed, kRunPurpose, static_cast<uint64_t>(generation));
  return scenario::derive_seed(g, static_cast<uint64_t>(genome) + 1, static_cast<uint64_t>(run)) & ((uint64_t{1} << 62) - 1);
}

std::string genome_text(const std::vector<int>& genome) {
  std::string s = "[";
  for (std::size_t i = 0; i < genome.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(genome[i]);
  }
  return s + "]";
}

// ---------------------------------------------------------------- records

namespace {
/// How many genes the agents read from `genome` (common/genome.hpp).
std::size_t genes_in(const std::vector<int>& genome, const scenario::Evolution& e) {
  return swarm::genome::parse(genome, {e.tf_count, e.promoter_threshold, e.max_genes, e.expression_rate}).size();
}
}  // namespace

Stats statistics(const Population& p, int generation, const scenario::Evolution& e) {
  Stats s;
  s.generation = generation;
  if (p.empty()) return s;
  const auto order = ranking(p);
  const auto& best = p[order.front()];
  s.best = best.fitness();
  s.best_genome = best.genome;
  s.best_genes = static_cast<int>(genes_in(best.genome, e));
  s.best_persistence = generation - best.born;
  const double n = static_cast<double>(p.size());
  for (const auto& ind : p) {
    s.mean += ind.fitness();
    s.mean_genes += static_cast<double>(genes_in(ind.genome, e));
    s.persistence += generation - ind.born;
  }
  s.mean /= n;
  s.mean_genes /= n;
  s.persistence /= n;
  double var = 0.0;
  for (const auto& ind : p) var += (ind.fitness() - s.mean) * (ind.fitness() - s.mean);
  s.sd = std::sqrt(var / n);
  return s;
}

std::string csv_header() {
  return "generation,best,mean,sd,mean_genes,best_genes,persistence,best_persistence,best_genome\n";
}

std::string csv_row(const Stats& s) {
  return std::to_string(s.generation) + "," + num(s.best) + "," + num(s.mean) + "," + num(s.sd) + "," +
         num(s.mean_genes) + "," + std::to_string(s.best_genes) + "," + num(s.persistence) + "," +
         std::to_string(s.best_persistence) + ",\"" + genome_text(s.best_genome) + "\"\n";
}

std::string population_json(const Population& p, int generation) {
  nlohmann::json j;
  j["generation"] = generation;
  j["individuals"] = nlohmann::json::array();
  for (const auto& ind : p) {
    j["individuals"].push_back({{"genome", ind.genome},
                                {"born", ind.born},
                                {"fitness_sum", ind.fitness_sum},
                                {"runs", ind.runs},
                                {"fitness", ind.fitness()}});
  }
  return j.dump() + "\n";
}

Population population_from_json(const std::string& text, int& generation) {
  try {
    const auto j = nlohmann::json::parse(text);
    generation = j.at("generation").get<int>();
    Population p;
    for (const auto& e : j.at("individuals")) {
      Individual ind;
      ind.genome = e.at("genome").get<std::vector<int>>();
      ind.born = e.at("born").get<int>();
      ind.fitness_sum = e.at("fitness_sum").get<double>();
      ind.runs = e.at("runs").get<int>();
      p.push_back(std::move(ind));
    }
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("bad population file: ") + e.what());
  }
}

// ---------------------------------------------------------------- processes

namespace {

std::atomic<int> g_stop{0};
void on_signal(int sig) { g_stop = sig; }

using text_file::read_text;
using text_file::write_atomic;

fs::path population_path(const fs::path& dir, int g) { return dir / ("population-" + std::to_string(g) + ".json"); }

/// A finished run folder of this seed, or nothing.
std::optional<double> reuse(const fs::path& run_dir, uint64_t seed, int window) {
  try {
    const auto j = nlohmann::json::parse(read_text(run_folder::path(run_dir, run_folder::File::kSummary)));
    if (j.value("status", "") != "completed" || j.value("seed", uint64_t{0}) != seed) return std::nullopt;
    return run_fitness(read_text(run_folder::path(run_dir, run_folder::File::kMetrics)), window);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

/// One evaluation run: a real `swarm run`, or `swarm_floor` (beside it) with the same scenario.
std::vector<std::string> run_command(const Config& c, const std::string& swarm_exe, const std::string& dir,
                                     uint64_t seed, const std::string& genome) {
  std::vector<std::string> argv;
  if (c.engine == "inprocess") {
    argv = {(fs::path(swarm_exe).parent_path() / "swarm_floor").string(), c.base, "--out", dir};
  } else {
    argv = {swarm_exe, "run", c.base, "--out", dir, "--quiet"};
  }
  argv.insert(argv.end(), {"--seed", std::to_string(seed), "--steps", std::to_string(c.steps_per_run)});
  if (c.engine == "inprocess") {
    argv.insert(argv.end(), {"--set", "mode=lockstep"});
  } else {
    argv.insert(argv.end(), {"--mode", "lockstep"});
  }
  if (c.robots) argv.insert(argv.end(), {"--robots", std::to_string(*c.robots)});
  for (const auto& s : c.set) argv.insert(argv.end(), {"--set", s});
  argv.insert(argv.end(), {"--set", "evolution.genome=" + genome});
  return argv;
}

/// Evaluates every genome of generation g (adds its runs to the sums).
/// Returns 0, or the exit code to end with.
int evaluate(Population& pop, int g, const Config& c, int jobs, const fs::path& dir, const Options& opt) {
  struct Task {
    int genome, run;
    uint64_t seed;
    fs::path dir;
  };
  std::vector<Task> tasks;
  for (int i = 0; i < static_cast<int>(pop.size()); ++i) {
    for (int r = 0; r < c.runs_per_genome; ++r) {
      tasks.push_back({i, r, run_seed(c.seed, g, i, r),
                       dir / ("gen-" + std::to_string(g)) / ("genome-" + std::to_string(i)) / ("run-" + std::to_string(r))});
    }
  }
  std::vector<double> result(tasks.size(), 0.0);
  process::Children kids;
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  const char* program = c.engine == "inprocess" ? "swarm_floor" : "swarm run";  // in the messages
  auto fail_run = [&](std::size_t k, const std::string& why) {
    std::cerr << "swarm evolve: " << tasks[k].dir.string() << ": " << why << "; fitness 0\n";
  };
  while (done < tasks.size()) {
    if (g_stop != 0) break;
    while (running.size() < static_cast<std::size_t>(jobs) && next < tasks.size() && g_stop == 0) {
      const std::size_t k = next++;
      const Task& t = tasks[k];
      if (const auto f = reuse(t.dir, t.seed, c.fitness_samples)) {
        result[k] = *f;
        ++done;
        continue;
      }
      std::error_code ec;
      fs::remove_all(t.dir, ec);
      fs::create_directories(t.dir, ec);
      const std::string genome = genome_text(pop[static_cast<std::size_t>(t.genome)].genome);
      const auto argv = run_command(c, opt.swarm_exe, t.dir.string(), t.seed, genome);
      try {
        running[kids.spawn(argv, {}, run_folder::path(t.dir, run_folder::File::kEvolveLog).string())] = k;
      } catch (const std::exception& e) {
        std::cerr << "swarm evolve: " << e.what() << "\n";
        kids.stop_all(30.0);
        return exit_code::kFailed;
      }
    }
    for (const auto& e : kids.reap()) {
      const auto it = running.find(e.pid);
      if (it == running.end()) continue;
      const std::size_t k = it->second;
      running.erase(it);
      ++done;
      if (g_stop != 0) continue;
      if (e.code == 0) {
        try {
          result[k] = run_fitness(read_text(run_folder::path(tasks[k].dir, run_folder::File::kMetrics)), c.fitness_samples);
        } catch (const std::exception& ex) {
          fail_run(k, ex.what());
        }
      } else if (e.code == exit_code::kBadInput) {
        std::cerr << "swarm evolve: " << tasks[k].dir.string() << ": " << program << " rejected its input (see "
                  << run_folder::path(tasks[k].dir, run_folder::File::kEvolveLog).string() << ")\n";
        kids.stop_all(30.0);
        return exit_code::kBadInput;
      } else {
        fail_run(k, std::string(program) + " exited with code " + std::to_string(e.code));
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (g_stop != 0) {
    kids.stop_all(30.0);
    return exit_code::kInterrupted;
  }
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    auto& ind = pop[static_cast<std::size_t>(tasks[k].genome)];
    ind.fitness_sum += result[k];
    ++ind.runs;
  }
  return exit_code::kOk;
}

std::string default_dir() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return "runs/evolve-" + std::string(buf) + "-" + std::to_string(getpid());
}

}  // namespace

int evolve(const Options& opt) {
  Config c;
  scenario::Scenario base;
  try {
    c = load_config(opt.config);
    if (opt.jobs) {
      if (*opt.jobs < 1 || *opt.jobs > 256) {
        throw ScenarioError("--jobs: key 'jobs': value '" + std::to_string(*opt.jobs) + "': out of range [1, 256]");
      }
      c.jobs = *opt.jobs;
    }
    if (opt.engine) {
      if (*opt.engine != "processes" && *opt.engine != "inprocess") {
        throw ScenarioError("--engine: key 'engine': value '" + *opt.engine + "': expected processes or inprocess");
      }
      c.engine = *opt.engine;
    }
    std::vector<std::string> over = {"steps=" + std::to_string(c.steps_per_run), "mode=lockstep"};
    if (c.robots) over.push_back("robots=" + std::to_string(*c.robots));
    over.insert(over.end(), c.set.begin(), c.set.end());
    base = scenario::load(c.base, over);
    if (base.algorithm != scenario::Algorithm::kEvolution) {
      throw ScenarioError(opt.config + ": key 'base': value '" + c.base + "': its algorithm is " +
                          scenario::to_string(base.algorithm) + ", not evolution");
    }
  } catch (const ScenarioError& e) {
    std::cerr << "swarm: " << e.what() << "\n";
    return exit_code::kBadInput;
  }

  const fs::path dir = opt.out ? fs::path(*opt.out) : fs::path(default_dir());
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    std::cerr << "swarm: --out: key 'out': value '" << dir.string() << "': cannot create the folder\n";
    return exit_code::kBadInput;
  }
  const fs::path stored = dir / "evolve.json";
  int last = 0;
  Population pop;
  try {
    if (fs::exists(stored)) {
      if (!opt.resume) {
        std::cerr << "swarm: --out: key 'out': value '" << dir.string()
                  << "': holds an evolution already (use --resume, or another folder)\n";
        return exit_code::kBadInput;
      }
      const Config old = config_from_json(read_text(stored));
      if (const auto k = config_mismatch(old, c); !k.empty()) {
        std::cerr << "swarm: " << opt.config << ": key '" << k << "': value differs from " << stored.string()
                  << ": cannot resume with another configuration\n";
        return exit_code::kBadInput;
      }
      // The last complete generation: files are written atomically, so each one
      // present is whole; take the longest unbroken sequence from 1.
      std::vector<Stats> rows;
      for (int g = 1; fs::exists(population_path(dir, g)); ++g) {
        int gen = 0;
        Population p = population_from_json(read_text(population_path(dir, g)), gen);
        if (gen != g) break;
        rows.push_back(statistics(p, g, base.evolution));
        pop = std::move(p);
        last = g;
      }
      // generations.csv again from the records: exactly one row per finished generation.
      std::string csv = csv_header();
      for (const auto& s : rows) csv += csv_row(s);
      write_atomic(dir / "generations.csv", csv);
    } else {
      write_atomic(dir / "generations.csv", csv_header());
    }
    write_atomic(stored, config_json(c));
  } catch (const std::exception& e) {
    std::cerr << "swarm: " << dir.string() << ": " << e.what() << "\n";
    return exit_code::kFailed;
  }

  process::record_stop_signals(on_signal);

  if (last >= c.generations) {
    std::cout << "evolve " << dir.string() << ": " << last << " generations already done\n";
    return exit_code::kOk;
  }
  if (last > 0) std::cout << "evolve " << dir.string() << ": resuming after generation " << last << "\n";
  pop = last > 0 ? next_generation(pop, c, last + 1) : initial_population(c);
  std::ofstream csv(dir / "generations.csv", std::ios::app);
  for (int g = last + 1; g <= c.generations; ++g) {
    const auto t0 = std::chrono::steady_clock::now();
    const int code = evaluate(pop, g, c, c.jobs, dir, opt);
    if (code != 0) {
      if (code == exit_code::kInterrupted) std::cerr << "swarm evolve: interrupted in generation " << g << " (resume with --resume)\n";
      return code;
    }
    const Stats s = statistics(pop, g, base.evolution);
    try {
      write_atomic(population_path(dir, g), population_json(pop, g));
    } catch (const std::exception& e) {
      std::cerr << "swarm: " << e.what() << "\n";
      return exit_code::kFailed;
    }
    csv << csv_row(s);
    csv.flush();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char buf[256];
    std::snprintf(buf, sizeof buf, "generation %d/%d: best %.4g, mean %.4g, sd %.4g, genes %.1f, persistence %.2f (%.1f s)\n",
                  g, c.generations, s.best, s.mean, s.sd, s.mean_genes, s.persistence, wall);
    std::cout << buf << std::flush;
    if (g_stop != 0) return exit_code::kInterrupted;
    if (g < c.generations) pop = next_generation(pop, c, g + 1);
  }
  return exit_code::kOk;
}

}  // namespace swarm::evolve
