// One YAML value as one line of text, for error messages that name the value.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace swarm::scenario {

/// The value as one line: scalars as written, other nodes in flow style; newlines,
/// carriage returns and tabs escaped, other control characters as '?'.
std::string describe(const YAML::Node& n);

}  // namespace swarm::scenario
