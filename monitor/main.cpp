// monitor: measures the swarm from ground truth and records the run (monitor/README.md).
#include <CLI/CLI.hpp>
#include <common/cli.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include "common/exit_codes.hpp"
#include "monitor/core/measures.hpp"
#include "monitor/core/recording.hpp"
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
  app.add_option("--domain", opt.domain, "DDS domain id")->check(swarm::cli::in_range(0, 230));
  app.add_option("--lease", opt.lease_s, "participant lease, seconds")->check(swarm::cli::in_range(0.01, 600));
  app.add_option("--world-timeout", opt.world_timeout_s, "seconds to wait for the world")
      ->check(swarm::cli::in_range(0.1, 86400));
  app.add_option("--after", opt.after,
                 "join the DDS domain only once this file exists (at most 10 s): swarm run's RUN_DIR/dds/world_ready, "
                 "so that the monitor finds a world that listens");
  app.add_flag("--resume", opt.resume,
               "carry on the record of --run-dir after a crash: cut it back to the last recorded snapshot, "
               "restore the measures' memory and skip the snapshots already recorded");
  // The one way another part of the run adds to its record (the launcher's run_failed):
  // the monitor stays the only writer of events.csv and run.sqlite.
  std::string add_kind, add_detail;
  long long add_step = 0;
  app.add_option("--add-event", add_kind,
                 "add one event row (this kind) to the record of --run-dir once its monitor has ended, and exit: "
                 "no DDS; the record is carried on as --resume does");
  app.add_option("--step", add_step, "with --add-event: the row's step")->check(swarm::cli::in_range(-1, 1e9));
  app.add_option("--detail", add_detail, "with --add-event: the row's detail");
  // The measures' table for the reports and the view (the build writes it to measures.json).
  app.add_flag_callback(
         "--measures-json",
         [] {
           std::fputs(swarm::monitor::measures_json().c_str(), stdout);
           throw CLI::Success();
         },
         "print every measure (column, type, when a run has it, mean, unit, words) as JSON, and exit")
      ->trigger_on_parse();
  swarm::cli::add_version(app, "monitor");
  if (const auto rc = swarm::cli::parse(app, argc, argv, "monitor")) return *rc;  // bad arguments: one line, 2
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const auto s = swarm::scenario::load(scenario_path, {});
    if (!add_kind.empty()) {
      swarm::monitor::add_event(s, opt.run_dir, {add_step, add_kind, -1, add_detail});
      return swarm::exit_code::kOk;
    }
    // For tests only (tests/integration/isolation_test.cpp): SWARM_TEST_BEFORE_HELLO=monitor:stop stops
    // the monitor (SIGSTOP) before its participant exists, as a machine that never schedules it would.
    if (const char* t = std::getenv("SWARM_TEST_BEFORE_HELLO"); t && std::strcmp(t, "monitor:stop") == 0) {
      spdlog::error("monitor: SWARM_TEST_BEFORE_HELLO=monitor:stop: stop before its participant");
      std::raise(SIGSTOP);
    }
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
