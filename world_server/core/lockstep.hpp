// The parts of one lockstep step that need no DDS (README "lockstep"): which
// frames go out, how the answers take effect, when a snapshot is due, and the
// run's first and last events. The Stepper's lockstep sequence (stepper.hpp,
// on(Tick)) steps a World with these; the world's DDS edge and the floor
// benchmark (tests/bench/floor.cpp) both drive that Stepper, the edge moving
// frames and answers over the wire, the floor within one process.
//
// One step: begin_step() (faults), due_frames(), an answer from every robot
// framed, apply_answers(), a snapshot if snapshot_due(), advance().
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "scenario/scenario.hpp"
#include "world_server/core/world.hpp"

namespace swarm::world {

/// The frames of the robots due at the current step, in robot id order; their
/// wakes are counted.
std::vector<Frame> due_frames(World& world);

/// The answers to this step's frames (`answered[robot]`, for the robots in
/// `due`) take effect in robot id order, whatever order they arrived in; the
/// answer of a robot that died meanwhile is dropped. Leaves them empty.
void apply_answers(World& world, const std::vector<int>& due, std::vector<std::optional<Command>>& answered);

/// A snapshot goes to the monitor after this step's commands: every
/// check_interval and every sample_interval steps (and a final one at the end).
bool snapshot_due(const scenario::Scenario& s, std::int64_t step);

/// The first event of a run of `robots` robots (at step 0, once every agent has joined).
Event run_started_event(const scenario::Scenario& s, int robots);
/// The last event of a run, at the step where it ended.
Event run_ended_event(std::int64_t step, bool interrupted, std::uint64_t dropped_messages);

}  // namespace swarm::world
