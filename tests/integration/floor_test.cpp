// The floor (tests/bench/floor.cpp) against real runs: swarm_floor steps the
// same World and Controllers in one process, without DDS; its records must be
// byte-identical to those of `swarm run --mode lockstep` with real processes.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "harness.hpp"

namespace swarm::test {
namespace {

/// events.csv without the rows only real processes have (their PIDs, their leases).
std::string world_events(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string line, out;
  while (std::getline(in, line)) {
    const bool process_row = line.find(",agent_joined,") != std::string::npos ||
                             line.find(",lease_lapsed,") != std::string::npos;
    if (!process_row) out += line + "\n";
  }
  return out;
}

/// Runs the scenario (`args`: scenario file and options) both ways and compares the records.
void expect_floor_equals_run(const std::string& name, const std::vector<std::string>& args) {
  const auto run = fresh_dir(name + "-run"), floor = fresh_dir(name + "-floor");
  std::vector<std::string> run_args{"run", "--mode", "lockstep", "--quiet", "--out", run};
  run_args.insert(run_args.end(), args.begin(), args.end());
  std::vector<std::string> floor_args{"--out", floor};
  floor_args.insert(floor_args.end(), args.begin(), args.end());
  const auto r = run_swarm(run_args);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto f = run_program(bin_dir() + "/swarm_floor", floor_args);
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("wall"), std::string::npos) << f.out;
  const std::string metrics = read_file(run + "/metrics.csv");
  EXPECT_GT(metrics.size(), 100u);
  EXPECT_EQ(metrics, read_file(floor + "/metrics.csv"));
  EXPECT_EQ(read_file(run + "/poses.csv"), read_file(floor + "/poses.csv"));
  EXPECT_EQ(world_events(run + "/events.csv"), world_events(floor + "/events.csv"));
  EXPECT_EQ(read_file(run + "/scenario.yaml"), read_file(floor + "/scenario.yaml"));
}

TEST(Floor, BetaRunEqualsRealLockstepRun) {
  expect_floor_equals_run("floor-beta", {"--robots", "20", "--steps", "20000", "--seed", "3"});
}

TEST(Floor, AlphaWithFaultsEqualsRealLockstepRun) {
  // A restart (kill with a duration), a freeze, bursty loss and delays with duplicates.
  expect_floor_equals_run(
      "floor-alpha-faults",
      {std::string(SWARM_SCENARIOS_DIR) + "/alpha.yaml", "--robots", "20", "--steps", "20000", "--seed", "5", "--set",
       "faults=[{at: 2000, duration: 3000, kind: loss, model: bursty, rate: 0.2, burst: 4},"
       " {at: 3000, duration: 1500, kind: kill, robot: 4}, {at: 6000, duration: 800, kind: freeze, robot: 7},"
       " {at: 9000, duration: 4000, kind: delay, steps: 3, jitter: 5, duplicate: 0.1}]"});
}

TEST(Floor, TaxisWithLightWakesEqualsRealLockstepRun) {
  expect_floor_equals_run("floor-taxis",
                          {std::string(SWARM_SCENARIOS_DIR) + "/taxis.yaml", "--robots", "20", "--steps", "20000", "--seed", "2"});
}

TEST(Floor, DifferentSeedGivesDifferentRecord) {
  // The comparison can fail: another seed on one side gives other poses.
  const auto a = fresh_dir("floor-seed-a"), b = fresh_dir("floor-seed-b");
  ASSERT_EQ(run_program(bin_dir() + "/swarm_floor", {"--robots", "10", "--steps", "2000", "--seed", "1", "--out", a}).code, 0);
  ASSERT_EQ(run_program(bin_dir() + "/swarm_floor", {"--robots", "10", "--steps", "2000", "--seed", "2", "--out", b}).code, 0);
  EXPECT_NE(read_file(a + "/poses.csv"), read_file(b + "/poses.csv"));
}

}  // namespace
}  // namespace swarm::test
