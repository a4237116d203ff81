// The DDSI port mapping of the run's participants and how a process tells that
// one is bound: the launcher picks free domains with them, swarm_watch waits
// for a run's world and monitor with them.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace swarm::wire {

/// Unicast discovery port of the participant with `index` on `domain`
/// (DDSI port mapping: 7400 + 250 domain + 10 + 2 index).
inline int discovery_port(int domain, int index) { return 7400 + 250 * domain + 10 + 2 * index; }

/// True when some socket of this network namespace holds UDP `port` (read from
/// /proc/net/udp and udp6; the port is never bound to find out).
inline bool udp_port_bound(int port) {
  // Read from the kernel's socket table, never by binding the port: a probe that
  // binds, even for a moment, can make the world's own bind fail (seen once in
  // a suite run: "failed to create unicast sockets").
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      // "  sl  local_address rem_address ...": local_address is ADDR:PORT in hex.
      std::istringstream f(line);
      std::string sl, local;
      if (!(f >> sl >> local)) continue;
      const auto colon = local.rfind(':');
      if (colon != std::string::npos && std::stoi(local.substr(colon + 1), nullptr, 16) == port)
        return true;
    }
  }
  return false;
}

}  // namespace swarm::wire
