// The scenario's agent_command: the program (and its own arguments) the
// launcher starts as each robot's process, the built-in robot_agent by default
// (robot_agent/README.md, "Writing your own robot program").
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "scenario/yaml_read.hpp"

namespace swarm::scenario {

/// agent_command as a string (split at blanks) or a list of strings; the first
/// is the program: a name without '/' (looked up when the robots start: in the
/// folder of swarm's own binaries, then on PATH), or a path, made absolute
/// against the current directory so that the resolved scenario.yaml names the
/// same file wherever it is read. Fails naming the key and value.
std::vector<std::string> read_agent_command(const FieldReader& r, const YAML::Node& n);

}  // namespace swarm::scenario
