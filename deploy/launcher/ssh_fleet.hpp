// `swarm run --hosts HOSTS.yaml`, its edge: checks every host over SSH (same
// build, UDP reaches the world, clock offset), starts `swarm run --distributed`
// here as a child, copies each host what its agents need, starts `swarm agents`
// there through the SSH session, and stops everything together. The pure part
// (hosts file, id split, scripts) is hosts.hpp.
#pragma once

#include <string>

#include "launcher/run.hpp"

namespace swarm::launcher {

/// `swarm run` with `--hosts`: the exit code of the run (0, 1, 130), 1 when a
/// host cannot be reached or fails to start (unless allow_missing: its robots
/// are lost at step 0), 2 on bad input (the hosts file, another build there).
int run_with_hosts(const RunOptions& opt, const std::string& hosts_file, bool allow_missing);

/// For `swarm agents --stop-on-stdin-eof` (what an SSH session runs): a
/// SIGTERM to this process once its stdin closes, i.e. when the session ends,
/// however it ends.
void stop_on_stdin_eof();

}  // namespace swarm::launcher
