// swarm: the launcher (DESIGN.md 1). `swarm run` starts a world, a monitor and
// one agent process per robot, and stops them all.
#include <CLI/CLI.hpp>

#include <iostream>

#include "launcher/run.hpp"

int main(int argc, char** argv) {
  CLI::App app{"swarm: a DDS-based multi-process swarm emulator"};
  app.require_subcommand(1);
  auto* run = app.add_subcommand("run", "run one swarm: a world, a monitor and one process per robot");
  swarm::launcher::RunOptions opt;
  std::string scenario;
  std::optional<int> robots;
  std::optional<long long> steps;
  std::optional<long long> seed;
  std::optional<std::string> mode;
  std::string out;
  run->add_option("scenario", scenario, "scenario YAML file (defaults when absent)");
  run->add_option("--robots", robots, "number of robots");
  run->add_option("--steps", steps, "number of steps");
  run->add_option("--seed", seed, "random seed");
  run->add_option("--mode", mode, "lockstep or realtime");
  run->add_option("--set", opt.overrides, "set a scenario key: key=value (value read as YAML); repeatable");
  run->add_option("--out", out, "run folder (default runs/<time>-<pid>)");
  run->add_option("--lease", opt.lease_s, "participant lease in seconds (how soon a dead agent is noticed)");
  run->add_flag("--quiet", opt.quiet, "no progress line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (!scenario.empty()) opt.scenario = scenario;
  // The named options are --set shorthands, applied before the explicit ones.
  std::vector<std::string> named;
  if (robots) named.push_back("robots=" + std::to_string(*robots));
  if (steps) named.push_back("steps=" + std::to_string(*steps));
  if (seed) named.push_back("seed=" + std::to_string(*seed));
  if (mode) named.push_back("mode=" + *mode);
  opt.overrides.insert(opt.overrides.begin(), named.begin(), named.end());
  if (!out.empty()) opt.out = out;
  if (*run) return swarm::launcher::run(opt);
  return 2;
}
