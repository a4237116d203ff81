// The child processes of `swarm sweep`: one `swarm run` each, in its own
// process group (a terminal's Ctrl-C reaches the sweep, which stops them), each
// told to stop (SIGTERM) if the sweep dies, whatever kills it.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace swarm::sweep {

struct ChildExit {
  pid_t pid = 0;
  int code = 0;  ///< exit code, or 128 + signal
};

class Pool {
 public:
  Pool() = default;
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  ~Pool();  ///< stops whatever still runs

  /// Starts argv[0] with argv, its output appended to `log`. Throws std::runtime_error.
  pid_t spawn(const std::vector<std::string>& argv, const std::string& log);
  /// Exited children, without blocking.
  std::vector<ChildExit> reap();
  std::size_t count() const { return pids_.size(); }
  /// SIGTERM to every child, SIGKILL to the ones left after `grace_s`; waits for all.
  void stop_all(double grace_s);

 private:
  std::vector<pid_t> pids_;
};

/// Records SIGINT, SIGTERM and SIGHUP: stop_requested() is the last one (0: none).
void catch_stop_signals();
int stop_requested();

}  // namespace swarm::sweep
