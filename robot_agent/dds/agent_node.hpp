// The agent's DDS edge: frames in, commands out, a controller in between. The
// built-in robot_agent and every program written with the SDK
// (robot_agent/sdk/swarm_sdk.hpp) run this same edge; only the controller
// behind the Brain interface differs.
#pragma once

#include <atomic>

#include "robot_agent/core/controller.hpp"
#include "scenario/scenario.hpp"

namespace swarm::agent {

struct AgentOptions {
  int id = 0;
  int domain = 0;
  double lease_s = 1.0;
};

/// What the edge needs of a controller: one decision per observation, under
/// the time contract of robot_agent/core/controller.hpp (steps never decrease;
/// the output holds until Decision::hold_until unless a sensor in wake_mask
/// changes), and the robot's status after it, for the record.
class Brain {
 public:
  virtual ~Brain() = default;
  virtual Decision step(const Observation& obs) = 0;
  virtual Status status() const = 0;
};

/// The built-in controller (robot_agent/core) behind the Brain interface.
class BuiltinBrain final : public Brain {
 public:
  BuiltinBrain(int id, ControllerParams params, std::uint64_t seed) : controller_(id, std::move(params), seed) {}
  Decision step(const Observation& obs) override { return controller_.step(obs); }
  Status status() const override { return controller_.status(); }

 private:
  Controller controller_;
};

/// Runs robot `opt.id` with `brain` until the world says stop, the world
/// disappears, or `stop`. Returns the process exit code.
int run_agent(const scenario::Scenario& s, const AgentOptions& opt, Brain& brain, const std::atomic<bool>& stop);

}  // namespace swarm::agent
