// The fork server's warm-up of a secured run (agent_fork_server): what every
// robot's secured participant would otherwise do first in its own process,
// done once before the forks: Cyclone's three DDS Security plugins loaded
// (a robot's dlopen of the same path then finds them), and OpenSSL's first use
// of each algorithm the plugins take (X.509 chains, S/MIME, ECDSA, ECDH, AES-GCM)
// on the run's own CA, governance and one robot's credentials.
#pragma once

#include <string>

namespace swarm::agent {

/// Warms up with the run PKI in `pki_dir` (RUN_DIR/security); whatever fails is
/// left to each robot, which then says what is wrong as an exec'd one would.
void warm_up_security(const std::string& pki_dir);

}  // namespace swarm::agent
