#include "world_server/core/lockstep.hpp"

#include <string>

namespace swarm::world {

std::vector<Frame> due_frames(World& world) {
  std::vector<Frame> frames;
  for (int i : world.due()) frames.push_back(world.take_frame(i));
  world.count_wake(frames.size());
  return frames;
}

void apply_answers(World& world, const std::vector<int>& due, std::vector<std::optional<Command>>& answered) {
  for (int i : due) {
    auto& a = answered[static_cast<std::size_t>(i)];
    if (a && world.alive(i)) world.apply(*a);
    a.reset();
  }
}

bool snapshot_due(const scenario::Scenario& s, std::int64_t step) {
  return step % s.check_interval == 0 || step % s.sample_interval == 0;
}

Event run_started_event(const scenario::Scenario& s, int robots) {
  return Event{0, "run_started", -1, std::string("mode=") + scenario::to_string(s.mode) + " robots=" + std::to_string(robots)};
}

Event run_ended_event(std::int64_t step, bool interrupted, std::uint64_t dropped_messages) {
  return Event{step, interrupted ? "run_interrupted" : "run_completed", -1,
               "steps=" + std::to_string(step) + " dropped_messages=" + std::to_string(dropped_messages)};
}

}  // namespace swarm::world
