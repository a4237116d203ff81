// `swarm run`: one world, one monitor and N agents on this host (README "Running a swarm").
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace swarm::launcher {

struct RunOptions {
  std::optional<std::string> scenario;  ///< scenario file; defaults when absent
  std::vector<std::string> overrides;   ///< "key=value", in order
  std::optional<std::string> out;       ///< run folder
  bool force = false;                   ///< --out may hold a finished run: it is overwritten
  double lease_s = 0.0;                 ///< agents' participant lease (how soon a dead robot is noticed); 0: by size
  int shard_size = 0;                   ///< agents per DDS domain; 0: default_shard_size(robots)
  int agent_nice = 0;                   ///< > 0: agents yield to the world, which keeps time
  int monitor_nice = 10;                ///< the monitor has a queue; it may lag
  std::string realtime_delivery = "at-decision";  ///< or "immediate"
  /// How this host's agents start (launcher/fleet.hpp): auto, fork or exec.
  std::string agent_spawn = "auto";
  bool quiet = false;                   ///< no progress line
  /// "auto": while the run runs, ask the kernel for zero CPU wake-up latency
  /// (/dev/cpu_dma_latency, when this process may open it); "off": do not.
  std::string cpu_latency = "auto";
  /// DDS Security (the run's own CA, identities, signed permissions: RUN_DIR/security).
  /// Unset: on for a distributed run (its traffic crosses a network), off on one
  /// host (loopback only), where it would cost 1.8x in lockstep (README, "DDS Security").
  std::optional<bool> security;
  // A swarm spread over several hosts (`--distributed`): the world and the
  // monitor here, bound to `host`; other hosts run the rest with `swarm agents`.
  bool distributed = false;
  std::string host;                     ///< this host's interface address (required with distributed)
  std::string local_ids;                ///< id spec of the agents run here too (distributed; default none)
  double startup_timeout_s = 0.0;       ///< how long the world waits for every agent; 0: 60 + 0.1 N (600 distributed)
};

/// The folder of the launcher's executable (where its sibling tools are).
std::string tool_dir();

/// Runs to completion, interruption or failure. Returns the exit code:
/// 0 completed, 1 failed, 2 bad input, 130 interrupted.
int run(const RunOptions& opt);

}  // namespace swarm::launcher
