// monitor: measures the swarm from ground truth and records the run (DESIGN.md 1).
#include <CLI/CLI.hpp>
#include <common/cli.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <csignal>

#include "monitor/dds/monitor_node.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm monitor"};
  std::string scenario_path;
  swarm::monitor::MonitorOptions opt;
  app.add_option("--scenario", scenario_path, "resolved scenario file")->required();
  app.add_option("--run-dir", opt.run_dir, "run folder")->required();
  app.add_option("--domain", opt.domain, "DDS domain id");
  app.add_option("--lease", opt.lease_s, "participant lease, seconds");
  app.add_option("--world-timeout", opt.world_timeout_s, "seconds to wait for the world");
  app.add_flag("--resume", opt.resume,
               "carry on the record of --run-dir after a crash: cut it back to the last recorded snapshot, "
               "restore the measures' memory and skip the snapshots already recorded");
  swarm::cli::add_version(app, "monitor");
  if (const auto rc = swarm::cli::parse(app, argc, argv, "monitor")) return *rc;  // bad arguments: one line, 2
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const auto s = swarm::scenario::load(scenario_path, {});
    return swarm::monitor::run_monitor(s, opt, g_stop);
  } catch (const swarm::scenario::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return swarm::exit_code::kBadInput;
  } catch (const std::exception& e) {
    spdlog::error("monitor: {}", e.what());
    return swarm::exit_code::kFailed;
  } catch (...) {
    std::fputs("monitor: an unexpected error\n", stderr);
    return swarm::exit_code::kFailed;
  }
}
