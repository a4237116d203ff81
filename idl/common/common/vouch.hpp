// Vouching without DDS Security. The launcher makes a secret per run; it goes
// to the run's processes in their environment (SWARM_RUN_SECRET) and to the
// run folder's dds/secret (0600, for `swarm fault` and other hosts' `swarm
// agents`), never onto the wire. A writer that only the run's own processes
// may have carries in its USER_DATA an HMAC under the secret of what it is (its
// role, the run, its participant's GUID prefix; a hello also its robot and
// pid). A participant that copies a USER_DATA it saw gains nothing: its own
// GUID differs. What this does not stop: a process that forges raw RTPS
// packets with the world's GUID (only DDS Security authenticates packets),
// and a process of the same user, which can read the secret.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace swarm::vouch {

/// HMAC-SHA256 under `secret` of the fields joined with '\n', in lowercase hex (64 characters).
std::string tag(const std::string& secret, const std::vector<std::string>& fields);

/// Equality of two tags in time that does not depend on where they differ.
bool same(const std::string& a, const std::string& b);

/// 32 bytes from the kernel's random source, in hex. Throws std::runtime_error when it fails.
std::string new_secret();

/// `n` bytes in lowercase hex.
std::string hex(const unsigned char* v, std::size_t n);

}  // namespace swarm::vouch
