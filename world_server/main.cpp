// world_server: owns time and physics and is the radio medium (world_server/README.md).
#include <CLI/CLI.hpp>
#include <common/cli.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <csignal>
#include <cstdlib>

#include "world_server/dds/world_node.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm world server"};
  std::string scenario_path;
  swarm::world::NodeOptions opt;
  app.add_option("--scenario", scenario_path, "resolved scenario file")->required();
  app.add_option("--run-dir", opt.run_dir, "run folder")->required();
  app.add_option("--domain", opt.domain, "DDS domain id")->check(swarm::cli::in_range(0, 230));
  app.add_option("--lease", opt.lease_s, "participant lease, seconds")->check(swarm::cli::in_range(0.01, 600));
  app.add_option("--shard-size", opt.shard_size, "agents per DDS domain (shard k on domain + k)")
      ->check(swarm::cli::in_range(1, 5000));
  std::string delivery = "at-decision";
  app.add_option("--realtime-delivery", delivery, "realtime radio deliveries: immediate or at-decision")
      ->check(CLI::IsMember({"immediate", "at-decision"}));
  app.add_option("--startup-timeout", opt.startup_timeout_s, "seconds to wait for every agent")
      ->check(swarm::cli::in_range(0.1, 86400));
  app.add_option("--launch-epoch", opt.launch_epoch_s, "launcher start, seconds since the epoch")
      ->check(swarm::cli::in_range(0, 1e11));
  swarm::cli::add_version(app, "world_server");
  if (const auto rc = swarm::cli::parse(app, argc, argv, "world_server")) return *rc;  // bad arguments: one line, 2
  opt.defer_deliveries = delivery == "at-decision";
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const auto s = swarm::scenario::load(scenario_path, {});
    const int rc = swarm::world::run_world(s, opt, g_stop);
    if (rc != 0) {
      // A failed start may leave DDS busy with hundreds of peers; do not wait on its teardown.
      spdlog::shutdown();
      std::_Exit(rc);
    }
    return rc;
  } catch (const swarm::scenario::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return swarm::exit_code::kBadInput;
  } catch (const std::exception& e) {
    spdlog::error("world_server: {}", e.what());
    return swarm::exit_code::kFailed;
  } catch (...) {
    std::fputs("world_server: an unexpected error\n", stderr);
    return swarm::exit_code::kFailed;
  }
}
