// What an agent sends back for one decision (idl MotionCommand), at the wire's
// precision: wheel speeds and beta as float, the degree as a short. The agent's
// DDS edge writes it as it is; the floor benchmark (tests/bench/floor.cpp)
// hands it to its World directly, so both worlds see the same values.
#pragma once

#include <cstdint>
#include <optional>

#include "robot_agent/core/controller.hpp"

namespace swarm::agent {

struct Answer {
  int robot = -1;
  std::int64_t step = 0;        ///< the step this answers
  std::int64_t hold_until = 0;
  float left = 0.0f;            ///< units per step
  float right = 0.0f;
  std::uint8_t motion = 0;      ///< MotionKind
  std::uint8_t wake_mask = 0;
  std::uint8_t state = 0;       ///< State
  bool red = false;
  int group = 0;
  std::int16_t degree = 0;
  bool insider = false;
  bool outsider = false;
  float beta = 0.0f;
  std::optional<Message> broadcast;
};

/// Robot `id`'s answer at `step`: its decision `d` and its status `st` after it.
Answer answer_for(int id, std::int64_t step, const Decision& d, const Status& st);

}  // namespace swarm::agent
