// Agent processes that exited, as the launcher that started them reports them
// to the world: one line "robot pid code" per exit, appended to
// RUN_DIR/agent_exits.
//
// Why a file, and why the launcher: the world learns of an agent's death from
// its hello instance going not-alive, but an agent that dies before its hello
// has no instance, and the world does not know its PID either (the hello
// carries it), so it would wait out the start-up timeout (or, for a restarted
// agent, the restart timeout). The launcher knows at once: it reaps its
// children every 20 ms. A line appended by one write() to an O_APPEND file
// arrives whole, needs no topic and no discovery (the point at start-up, when
// nothing has matched yet), and survives the reader polling late. The world
// reads the new lines whenever it looks at the hellos and trusts a line only
// for the process it names (a PID it has not seen in a hello, or the one it
// has). `swarm run` and `swarm agents` both report; the world hears a report
// when it shares the folder (`swarm run`'s own agents, or `swarm agents` on the
// same host or a shared file system). Agents on another host with a copy of
// the folder are not heard this way and still meet the timeouts.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "common/run_folder.hpp"

namespace swarm::wire {

struct AgentExit {
  int robot = -1;
  long pid = 0;
  int code = 0;  ///< exit code, or 128 + signal
};

inline std::string agent_exits_path(const std::string& run_dir) {
  return run_folder::path(run_dir, run_folder::File::kAgentExits).string();
}

/// Appends one exit (one write(): a reader never sees half a line).
inline void report_agent_exit(const std::string& run_dir, const AgentExit& e) {
  const std::string line = std::to_string(e.robot) + ' ' + std::to_string(e.pid) + ' ' + std::to_string(e.code) + '\n';
  const int fd = ::open(agent_exits_path(run_dir).c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return;
  [[maybe_unused]] const ssize_t n = ::write(fd, line.data(), line.size());
  ::close(fd);
}

/// Reads the exits reported since the last call.
class AgentExitReader {
 public:
  explicit AgentExitReader(std::string run_dir) : path_(agent_exits_path(run_dir)) {}

  std::vector<AgentExit> take() {
    std::vector<AgentExit> out;
    std::ifstream in(path_, std::ios::binary);
    if (!in) return out;
    in.seekg(offset_);
    std::string line;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // no newline yet: read it whole next time
      offset_ += static_cast<std::streamoff>(line.size()) + 1;
      AgentExit e;
      if (std::sscanf(line.c_str(), "%d %ld %d", &e.robot, &e.pid, &e.code) == 3) out.push_back(e);
    }
    return out;
  }

 private:
  std::string path_;
  std::streamoff offset_ = 0;
};

}  // namespace swarm::wire
