// `swarm fault RUN_DIR KIND key=value ...`: one live fault for a running run,
// checked here first, then sent to the run's world, which answers whether it
// took it and from which step (or why not).
#pragma once

#include <string>
#include <vector>

namespace swarm::launcher {

/// Returns the exit code: 0 accepted, 2 bad input (here or the world's verdict), 1 no run to talk to.
int fault_command(const std::string& run_dir, const std::vector<std::string>& words, double timeout_s);

}  // namespace swarm::launcher
