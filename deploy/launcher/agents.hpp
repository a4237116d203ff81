// A swarm spread over several hosts: what `swarm run --distributed` leaves in
// RUN_DIR/dds/distributed.json, and `swarm agents`, which runs a slice of the
// run's agents on another host against that world.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "launcher/cyclone_config.hpp"

namespace swarm::launcher {

/// RUN_DIR/dds/distributed.json: everything `swarm agents` needs besides scenario.yaml.
struct DistributedInfo {
  std::string world;            ///< the world's (and the monitor's) address
  int domain = 0;               ///< first DDS domain; shard k on domain + k
  int shards = 1;
  int shard_size = 128;
  double lease_s = 1.0;         ///< agents' participant lease
  int robots = 0;
  std::vector<int> local_ids;   ///< the agents the world's host runs itself
  std::string run_id;           ///< the run's id (SWARM_RUN_ID of its processes); may be empty
};

/// Bad input: what() is one line naming the option or file, the key and the value.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string to_json_text(const DistributedInfo& info);
/// Reads `path`; throws InputError naming the file and the key.
DistributedInfo read_distributed(const std::string& path);

/// True when `addr` is a dotted IPv4 address.
bool is_ipv4(const std::string& addr);
/// This host's address on the route to `addr` (a UDP socket connected to it), or "".
std::string local_address_towards(const std::string& addr);

/// The star of a distributed run seen from a host with interface address `host`.
DdsLayout distributed_layout(const DistributedInfo& info, const std::string& host);

struct AgentsOptions {
  std::string run_dir;
  std::string ids;                    ///< id spec, "0-9,12"
  std::optional<std::string> host;    ///< this host's interface address (default: the route to the world)
  std::optional<std::string> world;   ///< overrides distributed.json's world address
  int agent_nice = 0;
  std::string agent_spawn = "auto";   ///< fork, exec or auto (launcher/fleet.hpp)
  std::string bin_dir;                ///< holds robot_agent
};

/// `swarm agents`: 0 when every agent exited cleanly, 1 when some exited early,
/// 2 on bad input, 130 when interrupted.
int agents(const AgentsOptions& opt);

}  // namespace swarm::launcher
