#include "world_server/core/live_faults.hpp"

#include <exception>
#include <utility>

#include "scenario/yaml_input.hpp"

namespace swarm::world {

LiveFaultReply take_live_fault(World& world, const std::string& text, int robots, int& next_index) {
  LiveFaultReply r;
  try {
    const YAML::Node n = scenario::parse_yaml(text, "swarm fault", "fault");
    scenario::Fault f = scenario::parse_fault(n, "swarm fault", "fault", robots, next_index, true);
    if (f.at >= 0 && f.at < world.step()) {
      throw scenario::ScenarioError("swarm fault: key 'fault.at': value '" + std::to_string(f.at) +
                                    "': that step has passed (the run is at step " + std::to_string(world.step()) + ")");
    }
    ++next_index;
    // "Now" is the next step: this one may be under way.
    if (f.at < 0 || f.at == world.step()) f.at = world.step() + 1;
    r.accepted = true;
    r.at = f.at;
    r.id = f.id;
    r.message = "scheduled";
    world.add_event(Event{world.step(), "fault_received", -1, "id=" + f.id + " " + f.yaml});
    world.schedule(std::move(f));
  } catch (const std::exception& e) {
    r = LiveFaultReply{false, world.step(), "", e.what()};
    world.add_event(Event{world.step(), "fault_rejected", -1, r.message});
  }
  return r;
}

}  // namespace swarm::world
