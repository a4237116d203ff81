// What `swarm run` tells the user: the progress line while the run runs, and at
// the end summary.json (the monitor's, merged with what only the launcher
// knows) and its printed form.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "launcher/supervisor.hpp"
#include "scenario/scenario.hpp"

namespace swarm::launcher {

namespace fs = std::filesystem;

/// Prints "[swarm] step k/n ..." (or "starting N agents...") over the last line of stderr.
void print_progress(const fs::path& dir, const scenario::Scenario& s, double elapsed_s);

/// This host's agents' CPU seconds (all of them, reaped or alive) at a moment
/// `at_s` seconds after launch.
struct AgentCpu {
  double cpu_s = 0.0;
  double at_s = 0.0;
};

/// What the launcher adds to the monitor's summary.
struct LauncherFacts {
  Outcome outcome;
  double wall_s = 0.0;
  int domain = 0;
  int agent_processes = 0;
  bool distributed = false;
  bool secure = false;
  std::vector<int> local_ids;  ///< distributed only
  std::string host;            ///< distributed only
  int agents_exited_early = 0;
  bool cpu_latency_held = false;
  int monitor_restarts = 0;
  int process_orders = 0;
  std::uint64_t rejected_process_orders = 0;
  double world_cpu_s = 0.0, monitor_cpu_s = 0.0, agents_cpu_s = 0.0;
  std::optional<AgentCpu> agents_at_first_step, agents_at_last_step;
};

/// DIR/summary.json as the monitor left it (an object with the scenario's keys
/// and successful = false when there is none or it is unreadable).
nlohmann::json read_monitor_summary(const fs::path& dir, const scenario::Scenario& s);
/// The monitor's summary `j` with the launcher's facts, the world's statistics
/// (world_stats.json), the last sample's alive count and the agents' rejected frames merged in.
void merge_summary(nlohmann::json& j, const fs::path& dir, const LauncherFacts& f);
/// The summary on stdout, a few lines.
void print_summary(const fs::path& dir, const nlohmann::json& j);

}  // namespace swarm::launcher
