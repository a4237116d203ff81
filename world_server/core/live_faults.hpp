// A fault sent while the run runs (`swarm fault`, the swarm_fault topic):
// checked and scheduled, or rejected with its one-line reason. Free of DDS: the
// world's edge (world_server/dds/fault_desk.cpp) reads the text and writes the reply.
#pragma once

#include <cstdint>
#include <string>

#include "world_server/core/world.hpp"

namespace swarm::world {

/// What the sender of a live fault is told.
struct LiveFaultReply {
  bool accepted = false;
  std::int64_t at = 0;  ///< the step it starts at (rejected: the current step)
  std::string id;       ///< its id (for a later clear), empty when rejected
  std::string message;  ///< "scheduled", or why not
};

/// Schedules the fault in YAML `text` from the next step on (or its own later
/// `at`); a text that is not a fault of a run of `robots` robots, whatever it
/// holds, is rejected: the world never dies of a message. Both are recorded
/// (fault_received, fault_rejected). `next_index` numbers the timeline's
/// entries (default ids); it advances when one is accepted.
LiveFaultReply take_live_fault(World& world, const std::string& text, int robots, int& next_index);

}  // namespace swarm::world
