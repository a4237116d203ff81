// Which host a process runs on, as the world compares it with an agent's hello:
// the hostname plus the network namespace, so that agents in another network
// namespace of the same machine count as another host (their lapsed lease is a
// lost robot, not a starved local process).
#pragma once

#include <unistd.h>

#include <string>

namespace swarm {

/// "hostname/net:[4026531840]" (just the hostname when /proc is unreadable).
inline std::string host_id() {
  char name[256] = {0};
  gethostname(name, sizeof name - 1);
  char ns[64] = {0};
  const ssize_t n = readlink("/proc/self/ns/net", ns, sizeof ns - 1);
  return n > 0 ? std::string(name) + "/" + std::string(ns, static_cast<std::size_t>(n)) : std::string(name);
}

}  // namespace swarm
