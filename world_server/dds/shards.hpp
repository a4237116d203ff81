// The world's agent-facing DDS entities, one shard per DDS domain: shard k of
// the agents (robots k*S .. (k+1)*S-1) lives on domain + k. Discovery is
// quadratic within a domain (every agent learns of every frame writer), so
// shards keep it to S^2 per shard. Shard 0 shares the world's own domain with
// the monitor.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dds/dds.hpp"
#include "world_server/core/stepper.hpp"
#include "world_server/dds/world_node.hpp"

namespace swarm::world {

struct Shard {
  wire::Entity pp;
  wire::Entity t_cmd, t_frame, t_hello;
  wire::Entity cmd_reader, hello_reader;
  wire::Entity publications;  ///< the built-in DCPSPublication reader (foreign writers, world_node.cpp)
  std::map<dds_instance_handle_t, int> instance_robot;             ///< hello instances -> robots
  std::map<dds_instance_handle_t, ParticipantId> command_writers;  ///< command writers' participants
};

/// The shards of a run of `n` robots, `shard_size` a shard.
std::vector<Shard> make_shards(const NodeOptions& opt, int n, int shard_size);

/// A frame writer per robot, each in the robot's own partition (a frame crosses
/// the wire only to the one agent that reads it), marked as the world's for the run `key`.
std::vector<wire::Entity> make_frame_writers(const std::vector<Shard>& shards, int n, int shard_size, const wire::RunKey& key);

}  // namespace swarm::world
