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
#include <utility>
#include <vector>

#include "common/progress.hpp"
#include "common/run_folder.hpp"
#include "launcher/supervisor.hpp"
#include "scenario/scenario.hpp"

namespace swarm::launcher {

namespace fs = std::filesystem;

/// swarm run's progress on stderr, from the world's progress file: "[swarm] step
/// k/n (p%)  alive a/N  r steps/s  ETA t  e s" (or "starting N agents..."), after
/// a first line "[swarm] unauthenticated (--security off): ..." in a run without DDS Security,
/// rewritten in place every 200 ms on a terminal, a plain line every 5 s
/// otherwise (a log), and a last line when the run has ended.
class RunProgress {
 public:
  RunProgress(fs::path dir, const scenario::Scenario& s, bool tty, bool authenticated)
      : dir_(std::move(dir)), s_(s), tty_(tty), authenticated_(authenticated), due_(tty ? 0.2 : 5.0) {}
  /// Called from the supervision loop; prints when a line is due.
  void tick(double elapsed_s);
  /// After the run: the last line (the mean rate over the stepping, no ETA).
  void finish(double elapsed_s);

 private:
  std::string line(double elapsed_s, bool last);
  bool read();  ///< the world's progress file into step_, steps_, alive_; false while there is none
  fs::path dir_;
  const scenario::Scenario& s_;
  bool tty_;
  bool authenticated_;
  bool told_ = false;  ///< the unauthenticated line printed
  progress::RateMeter rate_;
  progress::Every due_;
  std::optional<std::pair<double, long long>> first_;  ///< the first reading that had stepped: wall s, step
  long long step_ = 0, steps_ = 0;
  int alive_ = 0;
  bool read_ = false;
};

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
  std::string agent_spawn;     ///< how this host's agents started: "fork" (the fork server) or "exec"; "" none here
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
  std::string robot_program = "robot_agent";  ///< the program every robot ran (agent_command's first word, its file name)
  std::optional<AgentCpu> agents_at_first_step, agents_at_last_step;
};

/// The robot program's name: the file name of agent_command's first word.
std::string robot_program_name(const scenario::Scenario& s);
/// The first line of the agents' log that reads as an error: "PROGRAM: ..." (the
/// one-line convention of a bad argument), an spdlog [error] or [critical]
/// line, or a line with "error" in it; "" when there is none.
std::string first_error_line(const fs::path& agents_log, const std::string& program);

/// Why the world's start-up failed (its world_stats.json's one line: the
/// timeout, how many agents joined, which role lagged); nothing when it did not.
std::optional<std::string> world_startup_failure(const fs::path& dir);

/// DIR/summary.json as the monitor left it (an object with the scenario's keys
/// and successful = false when there is none or it is unreadable).
nlohmann::json read_monitor_summary(const fs::path& dir, const scenario::Scenario& s);
/// The monitor's summary `j` with the launcher's facts, the world's statistics
/// (world_stats.json), the last sample's alive count and the agents' rejected frames merged in.
void merge_summary(nlohmann::json& j, const fs::path& dir, const LauncherFacts& f);
/// The summary on stdout, a few lines.
void print_summary(const fs::path& dir, const nlohmann::json& j);

}  // namespace swarm::launcher
