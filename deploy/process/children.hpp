// The children of a run's launcher (its world, monitor and agents; also swarm
// evolve's runs), started by spawn() of process.hpp. Every child dies with its
// parent (PR_SET_PDEATHSIG), lives in one process group of these children, and
// writes its output to a log file.
#pragma once

#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

#include "process/process.hpp"

namespace swarm::process {

/// User + system CPU seconds a live (or not yet reaped) process has used so
/// far, its live threads, from /proc/PID/task/*/schedstat (ns); 0 when it cannot be read.
double cpu_s_so_far(pid_t pid);

class Children {
 public:
  ~Children();  ///< kills whatever is still running

  /// Starts `argv` with extra environment `env` ("K=V"), output to `log`, at
  /// scheduling priority `nice` (added to the launcher's). Throws on failure.
  /// With `hold_sigterm`, the program starts with SIGTERM blocked (the mask
  /// survives exec): a SIGTERM that comes before it installed its handler
  /// waits for the program to unblock it (robot_agent does, right after), and
  /// does not kill it by the default action. Only for programs that unblock it.
  pid_t spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env,
              const std::string& log, int nice = 0, bool hold_sigterm = false);
  /// How spawn() would start that child (its group, death signal, SIGINT ignored):
  /// for spawn(const Spawn&) with a change, or for a fork server's request.
  Spawn prepare(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                const std::string& log, int nice = 0, bool hold_sigterm = false) const;
  /// Starts `s` (made by prepare()) as one of these children. Throws on failure.
  pid_t spawn(const Spawn& s);
  /// Counts `pid`, a child started by other means (a fork server's, orphaned
  /// to this child subreaper), as one of these children: reaped, signalled and
  /// stopped as the others.
  void adopt(pid_t pid, const std::string& name);
  /// Reaps exited children without blocking.
  std::vector<Exit> reap();
  void signal(pid_t pid, int sig);
  /// Sends `sig` to every running child.
  void signal_all(int sig);
  bool running(pid_t pid) const { return running_.count(pid) > 0; }
  std::size_t count() const { return running_.size(); }
  /// Waits until none of `pids` runs or `timeout_s` passes; returns their exits.
  std::vector<Exit> wait_for(const std::vector<pid_t>& pids, double timeout_s);
  /// SIGTERM, then SIGKILL after `grace_s`, for every child; waits for all.
  std::vector<Exit> stop_all(double grace_s);

 private:
  std::map<pid_t, std::string> running_;
  pid_t group_ = 0;
};

}  // namespace swarm::process
