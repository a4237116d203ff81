// The world's IDL <-> value-type conversions: commands in, frames and
// snapshots out. The wire types stay in this folder.
#pragma once

#include <cstdint>
#include <vector>

#include "dds/dds.hpp"
#include "world_server/core/world.hpp"

namespace swarm::world {

Command command_from_wire(const swarm_wire_MotionCommand& m);

/// Writes robot f.robot's frame; `answer`: lockstep, an answer is awaited; `stop`: the run is over.
/// Returns dds_write's code: DDS_RETCODE_TIMEOUT when the writer's history was too
/// full for its max_blocking_time (the frame was not written); throws on other failures.
dds_return_t write_frame(dds_entity_t writer, const Frame& f, bool answer, bool stop);

/// One robot's ground truth on the wire, all but its odometry counts (steps_*);
/// r.heard borrows t.heard, which must outlive the write.
void robot_truth_to_wire(const RobotTruth& t, swarm_wire_RobotTruth& r);

/// Writes the world's ground truth at its current step with `events` to the monitor.
/// Returns DDS_RETCODE_TIMEOUT when the writer's history was too full for its
/// max_blocking_time (nothing was written); throws on other failures.
dds_return_t write_snapshot(dds_entity_t writer, const World& world, const std::vector<Event>& events, bool final,
                            double startup_s, double wall_s, std::uint64_t dropped);

}  // namespace swarm::world
