#include "launcher/fleet.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace swarm::launcher {

AgentFleet::AgentFleet(Children& kids, FleetConfig config) : kids_(kids), config_(std::move(config)) {
  config_.shard_size = std::max(1, config_.shard_size);
}

std::vector<std::string> AgentFleet::argv(int robot) const {
  return {config_.bin_dir + "/robot_agent", "--scenario", config_.scenario, "--id", std::to_string(robot),
          "--domain", std::to_string(config_.domain + shard_of(robot)), "--lease", std::to_string(config_.lease_s)};
}

pid_t AgentFleet::start(int robot) {
  const auto k = static_cast<std::size_t>(shard_of(robot));
  if (robot < 0 || k >= config_.shard_configs.size()) {
    throw std::runtime_error("robot " + std::to_string(robot) + " has no shard configuration");
  }
  // SWARM_IDENTITY names the robot's credentials in a secured run's configuration (launcher/security.hpp).
  // SIGTERM held until robot_agent has its handler: stopped during its start-up
  // (loading, argument parsing), an agent still exits 0, not by the signal.
  const pid_t pid = kids_.spawn(argv(robot),
                                {"CYCLONEDDS_URI=file://" + config_.shard_configs[k],
                                 "SWARM_IDENTITY=robot-" + std::to_string(robot)},
                                config_.log, config_.nice, /*hold_sigterm=*/true);
  // An earlier PID keeps naming the robot, so that its exit, reaped later, is still the robot's.
  pid_[robot] = pid;
  robot_[pid] = robot;
  return pid;
}

std::optional<int> AgentFleet::robot_of(pid_t pid) const {
  const auto it = robot_.find(pid);
  if (it == robot_.end()) return std::nullopt;
  return it->second;
}

pid_t AgentFleet::pid_of(int robot) const {
  const auto it = pid_.find(robot);
  return it == pid_.end() ? 0 : it->second;
}

std::vector<pid_t> AgentFleet::pids() const {
  std::vector<pid_t> out;
  for (const auto& [robot, pid] : pid_) out.push_back(pid);
  return out;
}

}  // namespace swarm::launcher
