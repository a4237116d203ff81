// swarm evolve over real swarm runs: a tiny GA completes, and an evolution
// stopped after one generation and resumed ends exactly like an uninterrupted one.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "harness.hpp"

namespace swarm::test {
namespace {

namespace fs = std::filesystem;

std::string write_config(const std::string& dir, int generations, long long steps = 3000) {
  const std::string path = dir + "/evolve-" + std::to_string(generations) + ".yaml";
  std::ofstream(path) << "base: " << SWARM_SCENARIOS_DIR << "/evolution.yaml\n"
                      << "population: 4\nelite: 2\ngenerations: " << generations << "\nruns_per_genome: 1\n"
                      << "steps_per_run: " << steps << "\nrobots: 10\njobs: 2\nseed: 11\ngenome_length: 60\n"
                      << "mutation_rate: 0.05\nfitness_samples: 4\nset: [sample_interval=500]\n";
  return path;
}

void expect_no_process_left(const std::string& dir) {
  EXPECT_TRUE(eventually([&] { return processes_with(dir).empty(); }, 10.0))
      << processes_with(dir).size() << " processes of " << dir << " still run";
}

std::vector<double> fitnesses(const std::string& file) {
  const auto j = nlohmann::json::parse(read_file(file));
  std::vector<double> out;
  for (const auto& i : j["individuals"]) out.push_back(i["fitness"].get<double>());
  return out;
}

TEST(Evolve, TinyGaCompletesAndResumesToTheSameResult) {
  const auto t0 = std::chrono::steady_clock::now();
  // Uninterrupted: 2 generations.
  const auto a = fresh_dir("evolve-a");
  auto r = run_swarm({"evolve", write_config(a, 2), "--out", a + "/ga"}, 200.0);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto csv = read_csv(a + "/ga/generations.csv");
  EXPECT_EQ(csv.header, (std::vector<std::string>{"generation", "best", "mean", "sd", "mean_genes", "best_genes",
                                                  "persistence", "best_persistence", "best_genome"}));
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.rows[0][0], "1");
  EXPECT_EQ(csv.rows[1][0], "2");
  EXPECT_EQ(csv.rows[0][6], "0") << "every genome is new in generation 1";
  for (int g = 1; g <= 2; ++g) {
    EXPECT_TRUE(fs::exists(a + "/ga/population-" + std::to_string(g) + ".json"));
    for (int i = 0; i < 4; ++i) {
      const auto run = a + "/ga/gen-" + std::to_string(g) + "/genome-" + std::to_string(i) + "/run-0";
      const auto s = nlohmann::json::parse(read_file(run + "/summary.json"));
      EXPECT_EQ(s["status"], "completed") << run;
      EXPECT_EQ(s["robots"], 10);
      EXPECT_EQ(s["steps"], 3000);
      EXPECT_EQ(s["mode"], "lockstep");
    }
  }
  const auto fit_a = fitnesses(a + "/ga/population-2.json");
  ASSERT_EQ(fit_a.size(), 4u);
  expect_no_process_left(a);

  // The same evolution with --engine inprocess (swarm_floor): the same generations, every run's
  // record byte for byte the real runs'.
  r = run_swarm({"evolve", write_config(a, 2), "--out", a + "/floor", "--engine", "inprocess"}, 200.0);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(read_file(a + "/floor/generations.csv"), read_file(a + "/ga/generations.csv"));
  for (int g = 1; g <= 2; ++g) {
    for (int i = 0; i < 4; ++i) {
      const auto rel = "/gen-" + std::to_string(g) + "/genome-" + std::to_string(i) + "/run-0/";
      for (const char* f : {"metrics.csv", "poses.csv"}) {
        const auto real = read_file(a + "/ga" + rel + f);
        EXPECT_FALSE(real.empty()) << rel << f;
        EXPECT_EQ(read_file(a + "/floor" + rel + f), real) << rel << f << " differs between the engines";
      }
    }
  }
  EXPECT_NE(read_file(a + "/floor/evolve.json").find("\"engine\": \"inprocess\""), std::string::npos);

  // The same evolution stopped after generation 1, then resumed to 2.
  const auto b = fresh_dir("evolve-b");
  r = run_swarm({"evolve", write_config(b, 1), "--out", b + "/ga"}, 200.0);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  ASSERT_EQ(read_csv(b + "/ga/generations.csv").rows.size(), 1u);
  const auto first_run = b + "/ga/gen-1/genome-0/run-0/summary.json";
  const auto before = fs::last_write_time(first_run);
  // Without --resume the folder is not reused.
  r = run_swarm({"evolve", write_config(b, 2), "--out", b + "/ga"}, 30.0);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  r = run_swarm({"evolve", write_config(b, 2), "--out", b + "/ga", "--resume"}, 200.0);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("resuming after generation 1"), std::string::npos) << r.out;
  const auto csv_b = read_csv(b + "/ga/generations.csv");
  ASSERT_EQ(csv_b.rows.size(), 2u) << "exactly one more row";
  EXPECT_EQ(fs::last_write_time(first_run), before) << "generation 1 is not redone";
  EXPECT_EQ(read_file(b + "/ga/generations.csv"), read_file(a + "/ga/generations.csv"));
  EXPECT_EQ(fitnesses(b + "/ga/population-2.json"), fit_a) << "same seed, same fitness values";
  // Resuming a finished evolution does nothing.
  r = run_swarm({"evolve", write_config(b, 2), "--out", b + "/ga", "--resume"}, 30.0);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(read_csv(b + "/ga/generations.csv").rows.size(), 2u);
  // Generation 2 as if interrupted after its last run: it is redone from its
  // start, reusing the completed run folders (no run again), to the same result.
  const auto last_run = b + "/ga/gen-2/genome-3/run-0/summary.json";
  const auto last_before = fs::last_write_time(last_run);
  fs::remove(b + "/ga/population-2.json");
  r = run_swarm({"evolve", write_config(b, 2), "--out", b + "/ga", "--resume"}, 200.0);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(fs::last_write_time(last_run), last_before) << "a completed run is reused";
  EXPECT_EQ(read_file(b + "/ga/generations.csv"), read_file(a + "/ga/generations.csv"));
  expect_no_process_left(b);
  std::cout << "[evolve] " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
            << " s\n";
}

TEST(Evolve, BadConfigIsOneLineAndExit2) {
  const auto d = fresh_dir("evolve-bad");
  std::ofstream(d + "/e.yaml") << "population: 4\nelite: 9\n";
  auto r = run_swarm({"evolve", d + "/e.yaml", "--out", d + "/ga"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("e.yaml: key 'elite': value '9'"), std::string::npos) << r.err;
  std::ofstream(d + "/f.yaml") << "base: " << SWARM_SCENARIOS_DIR << "/evolution.yaml\nmutation: 0.1\n";
  r = run_swarm({"evolve", d + "/f.yaml", "--out", d + "/ga"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("f.yaml: key 'mutation': value '0.1': unknown key"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  std::ofstream(d + "/g.yaml") << "base: " << SWARM_SCENARIOS_DIR << "/evolution.yaml\nengine: floor\n";
  r = run_swarm({"evolve", d + "/g.yaml", "--out", d + "/ga"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("g.yaml: key 'engine': value 'floor': expected processes or inprocess"), std::string::npos)
      << r.err;
}

TEST(Evolve, SigintStopsEveryRunAndExits130) {
  const auto d = fresh_dir("evolve-int");
  const pid_t pid = start_swarm({"evolve", write_config(d, 1, 200000), "--out", d + "/ga"}, d);
  // Wait until both runs of the first pair step.
  const bool stepping = eventually(
      [&] {
        return fs::exists(d + "/ga/gen-1/genome-0/run-0/progress") && fs::exists(d + "/ga/gen-1/genome-1/run-0/progress");
      },
      60.0);
  EXPECT_TRUE(stepping);
  kill(pid, SIGINT);
  const int rc = wait_swarm(pid, 60.0);
  if (rc == -1) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  EXPECT_EQ(rc, 130);
  EXPECT_FALSE(fs::exists(d + "/ga/population-1.json")) << "an interrupted generation is not recorded";
  EXPECT_EQ(read_csv(d + "/ga/generations.csv").rows.size(), 0u);
  expect_no_process_left(d);
}

}  // namespace
}  // namespace swarm::test
