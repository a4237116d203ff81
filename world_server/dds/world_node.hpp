// The world's DDS edge: moves frames, commands and snapshots between the pure
// World and the wire, and runs the lockstep or realtime loop.
#pragma once

#include <atomic>
#include <string>

#include "scenario/scenario.hpp"

namespace swarm::world {

struct NodeOptions {
  std::string run_dir;         ///< where the progress file goes
  int domain = 0;              ///< the world's domain; agent shard k uses domain + k
  int shard_size = 128;        ///< agents per DDS domain
  bool defer_deliveries = true;  ///< realtime: hand deliveries over just before the receiver decides
  double lease_s = 5.0;        ///< the world's own participant lease (agents notice its death after this)
  double startup_timeout_s = 120.0;
  double launch_epoch_s = 0.0; ///< wall time (s since epoch) at which the launcher started
};

/// Runs one world until the last step, a stop request or a fatal error.
/// Returns the process exit code (0: run completed or stopped cleanly).
int run_world(const scenario::Scenario& s, const NodeOptions& opt, const std::atomic<bool>& stop);

}  // namespace swarm::world
