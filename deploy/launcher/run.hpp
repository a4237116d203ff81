// `swarm run`: one world, one monitor and N agents on this host (DESIGN.md 1).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace swarm::launcher {

struct RunOptions {
  std::optional<std::string> scenario;  ///< scenario file; defaults when absent
  std::vector<std::string> overrides;   ///< "key=value", in order
  std::optional<std::string> out;       ///< run folder
  double lease_s = 1.0;
  bool quiet = false;                   ///< no progress line
};

/// Runs to completion, interruption or failure. Returns the exit code:
/// 0 completed, 1 failed, 2 bad input, 130 interrupted.
int run(const RunOptions& opt);

}  // namespace swarm::launcher
