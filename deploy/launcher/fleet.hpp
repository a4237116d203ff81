// The agent processes of a run on this host: one robot_agent per robot, each on
// its shard's DDS domain with its shard's Cyclone configuration. Shared by
// `swarm run` and `swarm agents`; (re)starting a robot is start(robot).
#pragma once

#include <sys/types.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "launcher/process.hpp"

namespace swarm::launcher {

struct FleetConfig {
  std::string bin_dir;                     ///< holds robot_agent
  std::string scenario;                    ///< resolved scenario file
  int domain = 0;                          ///< shard k runs on domain + k
  int shard_size = 128;                    ///< robots per shard: robot i is in shard i / shard_size
  double lease_s = 1.0;                    ///< agents' participant lease
  std::vector<std::string> shard_configs;  ///< Cyclone XML file of each shard (absolute paths)
  std::string log;                         ///< every agent's output, appended
  int nice = 0;                            ///< scheduling niceness relative to the launcher
};

class AgentFleet {
 public:
  /// `kids` outlives the fleet and does the spawning, reaping and stopping.
  AgentFleet(Children& kids, FleetConfig config);

  /// Starts robot's agent process (again, after it exited); returns its PID. Throws on failure.
  pid_t start(int robot);
  /// The robot a PID of this fleet runs or ran (an earlier process of a restarted robot too).
  std::optional<int> robot_of(pid_t pid) const;
  /// The PID of robot's latest process (0: never started); it may have exited.
  pid_t pid_of(int robot) const;
  /// Every PID the fleet started last, one per robot, in robot order.
  std::vector<pid_t> pids() const;
  int shard_of(int robot) const { return robot / config_.shard_size; }
  /// The command line of robot's agent.
  std::vector<std::string> argv(int robot) const;
  const FleetConfig& config() const { return config_; }

 private:
  Children& kids_;
  FleetConfig config_;
  std::map<int, pid_t> pid_;
  std::map<pid_t, int> robot_;
};

}  // namespace swarm::launcher
