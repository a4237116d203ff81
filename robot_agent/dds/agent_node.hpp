// The agent's DDS edge: frames in, commands out, the controller in between.
#pragma once

#include <atomic>

#include "scenario/scenario.hpp"

namespace swarm::agent {

struct AgentOptions {
  int id = 0;
  int domain = 0;
  double lease_s = 1.0;
};

/// Runs robot `opt.id` until the world says stop, the world disappears, or `stop`.
/// Returns the process exit code.
int run_agent(const scenario::Scenario& s, const AgentOptions& opt, const std::atomic<bool>& stop);

}  // namespace swarm::agent
