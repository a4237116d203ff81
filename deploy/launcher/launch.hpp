// How `swarm run` starts its children on this host: the world, the monitor
// (fresh, resumed, or adding a row to its finished record) and the agents'
// fleet, each as a Command (its argv, extra environment, log and niceness)
// started in one place, start(). A different way of starting a child (another
// host, a wrapper command) changes these functions, not the supervision.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "launcher/fleet.hpp"
#include "common/run_folder.hpp"
#include "process/children.hpp"

namespace swarm::launcher {

/// One child's command line and surroundings.
struct Command {
  std::vector<std::string> argv;
  std::vector<std::string> env;  ///< extra environment, "K=V"
  std::string log;               ///< stdout and stderr, appended
  int nice = 0;                  ///< added to the launcher's niceness
};

/// What every command of a run is made from.
struct RunPlan {
  std::string bin;        ///< the folder of the tools (world_server, monitor, robot_agent)
  std::string dir;        ///< the run folder, as given
  int domain = 0;         ///< the world's DDS domain; shard k on domain + k
  int shards = 1;
  int shard_size = 32;
  double lease_s = 1.0;   ///< the agents' participant lease
  double startup_timeout_s = 60.0;
  double launch_epoch = 0.0;
  std::string realtime_delivery = "at-decision";
  int monitor_nice = 10;
  int agent_nice = 0;
  std::vector<std::string> agent_command = {"robot_agent"};  ///< the scenario's robot program and its arguments
  std::string agent_spawn = "auto";  ///< fork, exec or auto (FleetConfig::spawn)

  /// RUN_DIR/scenario.yaml, the resolved scenario every child reads.
  std::string scenario() const;
  /// RUN_DIR's file `f` (common/run_folder.hpp).
  std::string file(run_folder::File f) const;
  /// CYCLONEDDS_URI for the run folder's Cyclone file `f`.
  std::string uri(run_folder::File f) const;
};

Command world_command(const RunPlan& p);
/// `resume`: carry on the record after a crash (monitor --resume).
Command monitor_command(const RunPlan& p, bool resume);
/// The monitor adding one row to the finished record (monitor --add-event; no DDS).
Command add_event_command(const RunPlan& p, long long step, const std::string& kind, const std::string& detail);
/// The agents' fleet configuration (agents are started by AgentFleet::start).
FleetConfig fleet_config(const RunPlan& p);

/// Starts `c`; returns its PID. Throws std::runtime_error.
pid_t start(process::Children& kids, const Command& c);

}  // namespace swarm::launcher
