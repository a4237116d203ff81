// The monitor's DDS edge: snapshots in, metrics out, the run folder written.
#pragma once

#include <atomic>
#include <string>

#include "scenario/scenario.hpp"

namespace swarm::monitor {

struct MonitorOptions {
  std::string run_dir;
  int domain = 0;
  double lease_s = 5.0;            ///< the monitor's own participant lease
  double world_timeout_s = 180.0;  ///< give up when no world appears for this long
  double world_grace_s = 10.0;     ///< the world is lost after this long unmatched
  /// Carry on the record of run_dir after a crash (monitor --resume): cut the
  /// files back to the last committed snapshot, restore the measures' memory,
  /// skip the snapshots already recorded.
  bool resume = false;
  /// When not empty: the participant is made only once this file exists (or
  /// after 10 s): swarm run's RUN_DIR/dds/world_ready, written once the world
  /// listens, so that the monitor's first discovery message reaches it.
  std::string after;
};

/// Records one run until the world's final snapshot or `stop`. Returns the exit
/// code: 0 done (or stopped), 3 no world appeared, 4 the world was lost.
int run_monitor(const scenario::Scenario& s, const MonitorOptions& opt, const std::atomic<bool>& stop);

}  // namespace swarm::monitor
