// What the controller's unit tests build: neighbour lists and parameters.
#pragma once

#include <map>
#include <vector>

#include "robot_agent/core/controller.hpp"

namespace swarm::agent::test {

/// A Nlist from messages (sender -> message).
inline std::map<int, Message> nlist(const std::vector<Message>& ms) {
  std::map<int, Message> out;
  for (const auto& m : ms) out[m.sender] = m;
  return out;
}

inline ControllerParams params(scenario::Algorithm a) {
  ControllerParams p;
  p.algorithm = a;
  return p;
}

/// Default parameters without clock perturbation: every round lasts exactly `cadence`.
inline ControllerParams steady(scenario::Algorithm a = scenario::Algorithm::kBeta) {
  ControllerParams p = params(a);
  p.clock.probability = 0.0;
  p.clock.max_steps = 0;
  return p;
}

}  // namespace swarm::agent::test
