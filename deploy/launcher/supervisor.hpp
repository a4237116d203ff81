// The supervision rules of `swarm run`, free of processes, signals and the
// clock: the run's edge (run.cpp) hands in what happened (a child exited, a
// stop signal, the time, the size of the monitor's record) and carries out the
// orders it gets back (ask a child to stop, kill it, restart the monitor).
//
// The rules:
// - the world ends the run; it tells the monitor, which records the end and exits;
// - a stop signal (Ctrl-C) asks the world to stop (the monitor if the world is
//   gone): status interrupted, exit 130; a second one kills every child at once;
// - a world that exits with an error fails the run (unless interrupted) and the
//   monitor is asked to stop;
// - a monitor that dies mid-run is restarted with --resume, at most
//   Policy::monitor_restarts times; then (or when its restart fails) the run
//   fails and the world is asked to stop;
// - after the world ended, the monitor may still be working through its queue:
//   it is waited for while its record grows, and asked to stop after
//   Policy::monitor_quiet_s without growth;
// - a child asked to stop is killed after Policy::grace_s;
// - agents' exits do not end the run (the world records a robot's loss); an
//   agent that exits with an error and was not killed on a process order is
//   counted as exited early;
// - an agent that exits with kBadInput (2: the robot program refused its
//   arguments or scenario) fails the run with exit 2 unless it was
//   interrupted: the program, not the swarm, is at fault, and a run of the
//   others would measure the wrong thing;
// - at the end, a run that was not interrupted or failed is completed only if
//   the monitor recorded the final step.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/exit_codes.hpp"

namespace swarm::launcher {

/// The children the supervisor decides about (agents are counted, not supervised).
enum class Child { kWorld, kMonitor };

/// What the supervisor asks its edge to do.
struct Order {
  enum class Kind {
    kAskToStop,       ///< SIGTERM to `child`
    kKill,            ///< SIGKILL to `child`
    kKillAll,         ///< SIGKILL to every child (agents too)
    kRestartMonitor,  ///< start a monitor with --resume; report on_monitor_restarted / on_monitor_restart_failed
  };
  Kind kind;
  Child child = Child::kWorld;
  bool operator==(const Order&) const = default;
};

/// How the run ended: summary.json's status and message, and the exit code.
struct Outcome {
  std::string status = "completed";  ///< completed, interrupted, failed
  std::string message;               ///< why it failed (empty otherwise)
  int code = exit_code::kOk;
};

class Supervisor {
 public:
  struct Policy {
    int monitor_restarts = 3;       ///< restarts of a monitor that died mid-run
    double grace_s = 20.0;          ///< a child asked to stop is killed after this long
    double monitor_quiet_s = 30.0;  ///< after the world ended: a monitor whose record stops growing this long is asked to stop
  };
  /// `world_log`, `monitor_log`: named in the failure messages.
  Supervisor(Policy policy, std::string world_log, std::string monitor_log);

  /// A stop signal was received; `count`: how many so far. Call on every pass while any was.
  std::vector<Order> on_stop_signal(int count, double now_s);
  std::vector<Order> on_world_exit(int code, double now_s);
  std::vector<Order> on_monitor_exit(int code, double now_s);
  /// An agent exited; `ordered`: it was killed on the world's process order.
  void on_agent_exit(int code, bool ordered);
  /// The edge could not carry out kRestartMonitor.
  std::vector<Order> on_monitor_restart_failed(const std::string& why, double now_s);
  /// One pass of the supervision loop at `now_s`; `record_size`: the size of the
  /// monitor's record (metrics.csv), when it could be read. Asked for only while
  /// wants_record_size().
  std::vector<Order> tick(double now_s, std::optional<std::uintmax_t> record_size);
  bool wants_record_size() const { return world_done_ && !monitor_done_; }

  /// World and monitor both ended: the loop is over.
  bool done() const { return world_done_ && monitor_done_; }
  /// The outcome once done(); `record_completed`: the monitor's summary says it
  /// recorded the final step.
  Outcome finish(bool record_completed) const;
  /// The outcome so far.
  const Outcome& outcome() const { return outcome_; }
  int monitor_restarts() const { return monitor_restarts_; }
  int agents_exited_early() const { return agents_lost_; }
  int agents_refused_input() const { return agents_refused_; }

 private:
  void ask(std::vector<Order>& out, Child child, double now_s);
  void fail(const std::string& message);

  Policy policy_;
  std::string world_log_, monitor_log_;
  Outcome outcome_;
  bool interrupting_ = false;
  bool world_done_ = false, monitor_done_ = false;
  std::optional<double> world_asked_, monitor_asked_;
  double world_ended_ = 0.0;
  std::optional<double> monitor_progress_;  ///< when the record last grew (or the loop's first pass)
  std::uintmax_t record_size_ = 0;
  int monitor_restarts_ = 0;
  int agents_lost_ = 0;
  int agents_refused_ = 0;
};

}  // namespace swarm::launcher
