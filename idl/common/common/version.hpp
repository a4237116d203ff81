// The project version and the commit this build was made from, the same in
// every binary (`--version`): baked at configure time into one generated source
// (idl/common/version/version.cpp.in; CMake re-configures when the checkout's
// HEAD moves). The commit is `git rev-parse --short HEAD`, or "unknown" when the
// sources are not a git checkout.
#pragma once

#include <string>

namespace swarm {

/// The CMake project version, e.g. "0.1.0".
const char* version();
/// The short commit hash the build was configured from, or "unknown".
const char* commit();

/// What every binary's --version prints: "PROGRAM 0.1.0 (commit abc1234)".
inline std::string version_line(const std::string& program) {
  return program + " " + version() + " (commit " + commit() + ")";
}

}  // namespace swarm
