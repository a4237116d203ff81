// The agent processes of a run on this host: one robot program per robot (the
// scenario's agent_command, robot_agent by default), each on its shard's DDS
// domain with its shard's Cyclone configuration. Shared by `swarm run` and
// `swarm agents`; (re)starting a robot is start(robot).
#pragma once

#include <sys/types.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "process/children.hpp"
#include "process/fork_server.hpp"
#include "scenario/scenario.hpp"

namespace swarm::launcher {

struct FleetConfig {
  std::string bin_dir;                     ///< holds robot_agent (and programs named without a '/')
  /// The scenario's agent_command: the program, then its own arguments, which
  /// come before the launcher's (--scenario, --id, --domain, --lease).
  std::vector<std::string> agent_command = {"robot_agent"};
  std::string scenario;                    ///< resolved scenario file
  std::string pki_dir;                     ///< a secured run's RUN_DIR/security (the fork server warms up with it), else ""
  int domain = 0;                          ///< shard k runs on domain + k
  int shard_size = 128;                    ///< robots per shard: robot i is in shard i / shard_size
  double lease_s = 1.0;                    ///< agents' participant lease
  std::vector<std::string> shard_configs;  ///< Cyclone XML file of each shard (absolute paths)
  std::string log;                         ///< every agent's output, appended
  int nice = 0;                            ///< scheduling niceness relative to the launcher
  /// How agents start: "fork" (robot_agent --fork-server, started once, forks
  /// each robot), "exec" (a fork and exec per robot), "auto" (fork for the
  /// built-in robot_agent, exec for any other program). The launcher's own
  /// default is auto (--agent-spawn); a fleet made without saying execs.
  std::string spawn = "exec";
};

/// True when `command` (agent_command) is the built-in robot_agent alone: the
/// program a fork server can serve (any other program is exec'd).
bool forkable(const std::vector<std::string>& command, const std::string& bin_dir);

/// Throws ScenarioError ("--agent-spawn: value 'fork': why") when `spawn` cannot
/// start `command`'s agents: fork asked for another program than robot_agent.
void check_agent_spawn(const std::string& spawn, const std::vector<std::string>& command, const std::string& bin_dir);

/// The file the fleet executes for `program` (agent_command's first word): a name
/// without '/' is looked up in `bin_dir`, then in each folder of PATH; a path is
/// taken as it is. "" when that is no executable regular file.
std::string find_agent_program(const std::string& program, const std::string& bin_dir);

/// Throws ScenarioError ("ORIGIN: key 'agent_command': value '...': why") when
/// the program of `command` cannot be started from here, before anything starts.
void check_agent_command(const std::vector<std::string>& command, const std::string& bin_dir, const std::string& origin);

class AgentFleet {
 public:
  /// `kids` outlives the fleet and does the spawning, reaping and stopping.
  AgentFleet(process::Children& kids, FleetConfig config);

  /// Starts robot's agent process (again, after it exited); returns its PID. Throws on failure.
  pid_t start(int robot);
  /// Starts each of `robots` (the fork server's requests sent ahead of its
  /// answers). Throws on the first failure, the robots started before it kept.
  void start_all(const std::vector<int>& robots);
  /// The robot a PID of this fleet runs or ran (an earlier process of a restarted robot too).
  std::optional<int> robot_of(pid_t pid) const;
  /// The PID of robot's latest process (0: never started); it may have exited.
  pid_t pid_of(int robot) const;
  /// Every PID the fleet started last, one per robot, in robot order.
  std::vector<pid_t> pids() const;
  int shard_of(int robot) const { return robot / config_.shard_size; }
  /// The command line of robot's agent: agent_command (its program found as
  /// find_agent_program says), then --scenario, --id, --domain and --lease.
  std::vector<std::string> argv(int robot) const;
  const FleetConfig& config() const { return config_; }
  /// True when the fleet's robots are forked by its fork server.
  bool forks() const { return forks_; }
  /// The fork server's PID (0: none started); it is one of the Children but runs no robot.
  pid_t server_pid() const { return client_ ? client_->server() : 0; }
  bool is_server(pid_t pid) const { return pid > 0 && pid == server_pid(); }
  /// The fork server's argv: robot_agent --fork-server 3 and room for the longest
  /// robot command line (its environment names the scenario: SWARM_FORK_SERVER_SCENARIO).
  std::vector<std::string> server_argv() const;

 private:
  /// Starts the fork server on the first call; throws when it has exited since.
  process::ForkClient& server();
  std::vector<std::string> env(int robot) const;
  void record(int robot, pid_t pid);

  process::Children& kids_;
  FleetConfig config_;
  bool forks_ = false;
  std::unique_ptr<process::ForkClient> client_;
  std::map<int, pid_t> pid_;
  std::map<pid_t, int> robot_;
};

}  // namespace swarm::launcher
