// swarm_watch's DDS edge: joins a run's domain as one more participant, reads
// the monitor's RunInfo and MeasuresSample topics, prints the latest row.
#pragma once

#include <atomic>
#include <cstdio>
#include <string>

namespace swarm::monitor {

struct WatchOptions {
  std::string run_dir;
  int domain = 0;
  double timeout_s = 60.0;  ///< give up when no monitor answers for this long
  bool refresh = true;      ///< one refreshing line (a terminal); else one line per sample
  std::size_t width = 0;    ///< cut lines to this many characters (0: no limit)
  std::FILE* out = stdout;
};

/// Watches until the run ends (the monitor says so, or the launcher's
/// summary.json has a status) or `stop`. Returns 0 when the run ended, 1 when
/// no monitor answered within timeout_s, 130 when stopped.
int run_watch(const WatchOptions& opt, const std::atomic<bool>& stop);

}  // namespace swarm::monitor
