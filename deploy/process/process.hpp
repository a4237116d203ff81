// Child processes, in one place for every tool that starts them: the launcher
// (its world, monitor and agents: children.hpp's Children), `swarm
// sweep` (its `swarm run`s: Pool), `swarm evolve` (Children
// too), the SSH and Slurm placements (their sessions, with pipes) and
// the Slurm array task. spawn() forks and execs with the few choices these
// need; reap() and Pool wait for them; the stop signals (Ctrl-C, SIGTERM,
// SIGHUP) are recorded here too.
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace swarm::process {

/// How a child starts.
struct Spawn {
  std::vector<std::string> argv;  ///< argv[0] is the program (a path; with search_path a name in PATH too)
  std::vector<std::string> env;   ///< extra environment, "K=V"
  std::string log;                ///< stdout and stderr appended to this file ("": see the fds, else inherited)
  int in_fd = -1, out_fd = -1, err_fd = -1;  ///< stdin / stdout / stderr (pipes)
  bool null_stdin = true;         ///< without in_fd: stdin from /dev/null (false: inherited)
  int nice = 0;                   ///< added to the parent's niceness
  int death_signal = SIGKILL;     ///< what the child gets when the parent dies (PR_SET_PDEATHSIG)
  /// The process group: 0 a group of its own, else that group (the first
  /// child of a set is its group's leader).
  pid_t group = 0;
  bool ignore_sigint = false;     ///< SIGINT ignored: a terminal's Ctrl-C reaches the parent only
  /// SIGTERM blocked at exec (the mask survives it): for programs that unblock it
  /// once their handler is in (robot_agent), so an early SIGTERM waits for them.
  bool hold_sigterm = false;
  bool default_signals = false;   ///< SIGINT, SIGTERM, SIGHUP and SIGPIPE back to their default actions
  bool search_path = false;       ///< execvp (argv[0] looked up in PATH) instead of execv
  int pass_fd = -1;               ///< handed to the child as its fd 3, without close-on-exec (a fork server's socket)
};

/// Starts `s`; returns the child's PID. Throws std::runtime_error when fork fails
/// (an exec that fails ends the child with code 127).
pid_t spawn(const Spawn& s);

struct Exit {
  pid_t pid = 0;
  int code = 0;      ///< exit code, or 128 + signal
  bool signaled = false;
  int signal = 0;
  double cpu_s = 0.0;  ///< user + system CPU time the process used
  long max_rss_kb = 0;
};

/// One exited child: `pid`, or any child when pid is -1; nullopt when none has
/// exited (without `block`) or there is no such child.
std::optional<Exit> reap(pid_t pid, bool block = false);

/// A short command's outcome: its exit code (-1: it did not end within the
/// timeout and was killed, or could not start), stdout and stderr.
struct Captured {
  int code = -1;
  std::string out, err;
};
/// Runs argv (argv[0] looked up in PATH) with stdin from /dev/null, in a
/// process group of its own, and waits for it at most `timeout_s`.
Captured capture(const std::vector<std::string>& argv, double timeout_s);

/// The file `name` names: itself when it holds a '/', else the first
/// executable of that name in PATH; "" when there is none.
std::string find_program(const std::string& name);

/// Records SIGINT, SIGTERM and SIGHUP from now on (or calls `handler` instead):
/// stop_requested() is the last one received (0: none yet), stop_count() how many.
void record_stop_signals(void (*handler)(int) = nullptr);
int stop_requested();
int stop_count();

/// A set of children started alike, each in a process group of its own
/// (`swarm sweep`'s runs, a Slurm task's runs): spawned, reaped without
/// blocking, stopped together.
class Pool {
 public:
  Pool() = default;
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  ~Pool();  ///< stops whatever still runs (30 s grace)

  /// Starts argv with output appended to `log`, SIGTERM to it if this process dies
  /// (a `swarm run` stops its own processes on SIGTERM). Throws std::runtime_error.
  pid_t spawn(const std::vector<std::string>& argv, const std::string& log);
  /// Exited children, without blocking.
  std::vector<Exit> reap();
  std::size_t count() const { return pids_.size(); }
  /// SIGTERM to every child, SIGKILL to the ones left after `grace_s`; waits for all.
  void stop_all(double grace_s);

 private:
  std::vector<pid_t> pids_;
};

}  // namespace swarm::process
