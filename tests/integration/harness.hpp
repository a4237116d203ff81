// Helpers for integration tests: run the real launcher as a child process,
// read what it wrote, and look for processes it may have left behind.
#pragma once

#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

namespace swarm::test {

/// The folder holding swarm, world_server, robot_agent and monitor.
std::string bin_dir();

/// A fresh, empty folder under the build's temporary area.
std::string fresh_dir(const std::string& name);

struct Result {
  int code = -1;       ///< exit code (128 + signal when killed)
  std::string out;     ///< standard output
  std::string err;     ///< standard error
};

/// Runs bin/swarm with `args` and waits (at most timeout_s, then kills it).
/// With `one_core`, the launcher and everything it starts run on CPU 0 only.
Result run_swarm(const std::vector<std::string>& args, double timeout_s = 300.0, bool one_core = false);
/// Runs the executable `exe` with `args` and waits (at most timeout_s, then kills it).
Result run_program(const std::string& exe, const std::vector<std::string>& args, double timeout_s = 300.0,
                   bool one_core = false);

/// Busy processes that load every core until destroyed.
class CpuLoad {
 public:
  explicit CpuLoad(int processes);
  ~CpuLoad();
  CpuLoad(const CpuLoad&) = delete;
  CpuLoad& operator=(const CpuLoad&) = delete;

 private:
  std::vector<pid_t> pids_;
};

/// Starts bin/swarm with `args` in the background; its output goes to files in `dir`.
pid_t start_swarm(const std::vector<std::string>& args, const std::string& dir, bool one_core = false);
/// Starts `exe` with `args` in the background, as start_swarm does bin/swarm.
pid_t start_program(const std::string& exe, const std::vector<std::string>& args, const std::string& dir,
                    bool one_core = false);
/// Waits for a started launcher; returns its exit code (128 + signal), or -1 on timeout.
int wait_swarm(pid_t pid, double timeout_s);

/// A CSV file: header and rows of fields.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const;  ///< index, or -1
};
Csv read_csv(const std::string& path);

std::string read_file(const std::string& path);

/// A row of a run's events.csv.
struct Event {
  long long step = 0;
  std::string kind;
  int robot = -1;
  std::string detail;
};
/// DIR/events.csv's rows.
std::vector<Event> events_of(const std::string& dir);
/// Events of `kind` (for `robot`, when given).
std::vector<Event> find(const std::vector<Event>& es, const std::string& kind, int robot = -2);

/// The robot_agent process of robot `id` of the run in `run_dir` (0 if none).
pid_t robot_agent_pid(const std::string& run_dir, int id);
/// The UDP ports bound by process `pid` (its sockets' inodes looked up in /proc/net/udp).
std::vector<int> udp_ports_of(pid_t pid);

/// PIDs of running processes whose command line contains `needle`.
std::vector<pid_t> processes_with(const std::string& needle);

/// Waits until `pred()` is true or timeout; returns pred().
template <class P>
bool eventually(P&& pred, double timeout_s);

}  // namespace swarm::test

#include <chrono>
#include <thread>

template <class P>
bool swarm::test::eventually(P&& pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return pred();
}
