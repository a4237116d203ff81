// The launcher's end of process faults: the world publishes a ProcessOrder
// (kill, stop, cont, restart) for a robot; whichever launcher started that
// robot's agent carries it out. `swarm run` and `swarm agents` both serve them.
#pragma once

#include <map>
#include <memory>
#include <set>
#include <string>

#include "launcher/fleet.hpp"
#include "process/children.hpp"

namespace swarm::launcher {

class ProcessOrders {
 public:
  /// Joins `domain` (the world's) with the Cyclone configuration `config_xml` (XML text).
  ProcessOrders(int domain, const std::string& config_xml);
  ~ProcessOrders();
  ProcessOrders(const ProcessOrders&) = delete;
  ProcessOrders& operator=(const ProcessOrders&) = delete;

  /// Carries out the orders that arrived for robots of `fleet`; returns how many.
  /// A restart kills the robot's process if it still runs and starts a fresh one.
  int serve(AgentFleet& fleet, process::Children& kids, const std::string& log);
  /// Continues every agent this launcher stopped (before the run's agents are told to stop).
  void thaw_all(process::Children& kids);
  int carried_out() const { return carried_out_; }
  /// Orders refused because they did not come from the run's world.
  std::uint64_t rejected() const;
  /// True when `pid` was killed on the world's order (its exit is no failure).
  bool killed_by_order(pid_t pid) const { return killed_.count(pid) > 0; }

 private:
  struct Dds;
  std::unique_ptr<Dds> dds_;
  std::map<pid_t, int> stopped_;
  std::set<pid_t> killed_;
  int carried_out_ = 0;
};

}  // namespace swarm::launcher
