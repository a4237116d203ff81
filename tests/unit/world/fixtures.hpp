// What the world's unit tests build: hand-placed scenarios, and commands sent
// as an agent would.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "common/numbers.hpp"
#include "scenario/scenario.hpp"
#include "world_server/core/world.hpp"

namespace swarm::world::test {

/// A scenario with hand-placed robots (x, y, heading in degrees) and no noise.
inline scenario::Scenario placed(const std::vector<std::array<double, 3>>& poses) {
  constexpr double kDeg = kPi / 180.0;
  scenario::Scenario s;
  s.robots = static_cast<int>(poses.size());
  for (const auto& p : poses) s.initial_poses.push_back(scenario::InitialPose{p[0], p[1], p[2] * kDeg});
  s.noise.level = 0.0;
  s.noise.message_loss = 0.0;
  s.noise.ir = 0.0;
  s.noise.light = 0.0;
  s.noise.actuator = 0.0;
  return s;
}

/// Wheel speeds for `robot` answering `step`, held until `hold_until`, every IR sector watched.
inline Command drive(int robot, std::int64_t step, double left, double right, std::int64_t hold_until,
                     Motion motion = Motion::kForward) {
  Command c;
  c.robot = robot;
  c.step = step;
  c.left = left;
  c.right = right;
  c.motion = motion;
  c.hold_until = hold_until;
  c.wake_mask = 0x7;
  return c;
}

}  // namespace swarm::world::test
