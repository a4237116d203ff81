// The `main` every robot program shares, the built-in robot_agent and the SDK's
// programs alike: the launcher's command line (--scenario, --id, --domain,
// --lease; --help, --version), the resolved scenario, SIGINT / SIGTERM, the exit
// codes (README "Exit codes"), and the agent's DDS edge (agent_node.hpp) around
// the program's controller.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot_agent/dds/agent_node.hpp"
#include "scenario/scenario.hpp"

namespace swarm::agent {

/// What a program's controller is made from.
struct AgentSetup {
  int id = 0;
  const scenario::Scenario* scenario = nullptr;  ///< the run's resolved scenario (outlives the controller)
  std::uint64_t seed = 0;         ///< the robot's controller seed, derived from the run seed as robot_agent's
  std::vector<std::string> args;  ///< the program's own arguments (agent_command's after the program), in order
};

/// Thrown while making a controller for a bad argument of the program: exit 2,
/// what() as the one line.
struct BadArgument : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using BrainFactory = std::function<std::unique_ptr<Brain>(const AgentSetup&)>;

struct ProgramInfo {
  std::string name;                ///< in messages and --version
  std::string description;         ///< --help's first line
  bool own_arguments = false;      ///< false: an argument the launcher does not give is a bad argument
};

/// Parses the command line, loads the scenario, makes the controller with
/// `make` and runs the agent's edge. Returns the process exit code.
int agent_main(int argc, char** argv, const ProgramInfo& info, const BrainFactory& make);

/// `PROGRAM --fork-server FD [ROOM]`: the launcher's fork server for this
/// program's agents (deploy/process/fork_server.hpp, launcher/fleet.cpp). The
/// libraries are loaded once, here; each request forks a robot process that
/// runs agent_main with the request's command line and environment (its own
/// DDS participant, made after the fork: no Cyclone entity or thread exists
/// here); the scenario named by SWARM_FORK_SERVER_SCENARIO is parsed once,
/// here. True when argv asks for it.
bool is_fork_server(int argc, char** argv);
int agent_fork_server(int argc, char** argv, const ProgramInfo& info, const BrainFactory& make);

}  // namespace swarm::agent
