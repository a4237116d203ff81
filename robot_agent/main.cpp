// robot_agent: one robot. Sees only its own sensors and the radio, over DDS.
// The built-in controller (robot_agent/core) on the shared agent edge; a
// program written with the SDK (robot_agent/sdk) runs the same edge.
#include "robot_agent/dds/agent_main.hpp"

int main(int argc, char** argv) {
  using namespace swarm::agent;
  const ProgramInfo info{"robot_agent", "swarm robot agent: the built-in controller (the scenario's algorithm)", false};
  const BrainFactory make = [](const AgentSetup& a) -> std::unique_ptr<Brain> {
    return std::make_unique<BuiltinBrain>(a.id, ControllerParams::from(*a.scenario), a.seed);
  };
  // The launcher's fork server (launcher/fleet.cpp): each robot forked from here.
  if (is_fork_server(argc, argv)) return agent_fork_server(argc, argv, info, make);
  return agent_main(argc, argv, info, make);
}
