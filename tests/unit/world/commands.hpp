// Commands the world's unit tests send, as an agent would.
#pragma once

#include <cstdint>

#include "world_server/core/world.hpp"

namespace swarm::world::test {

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
