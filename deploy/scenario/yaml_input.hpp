// The one checked path by which YAML enters the emulator: scenario files,
// --set values, fault commands (swarm fault, the wire), sweep and evolve files.
// Whatever the text, the result is a tree or one ScenarioError line naming
// the source, the key and the value; never a crash.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>

namespace swarm::scenario {

/// Largest input accepted, in bytes (a scenario is a few kB).
constexpr std::size_t kMaxYamlBytes = 1 << 20;
/// Deepest nesting accepted.
constexpr int kMaxYamlDepth = 32;
/// Most nodes accepted in one tree.
constexpr std::size_t kMaxYamlNodes = 200000;

/// Parses `text` from `origin` (a file name, "--set", "swarm fault", ...);
/// `key` names what it is (empty for a whole file). Rejects text that is not
/// YAML, too long, too deep or too large, and any key that is not a plain
/// scalar (a list or a map used as a key).
YAML::Node parse_yaml(const std::string& text, const std::string& origin, const std::string& key = "");

/// Reads a whole input file: a regular file of at most kMaxYamlBytes. Errors
/// name `path` and `key` (the option or key that named the file).
std::string read_input_file(const std::string& path, const std::string& key);

}  // namespace swarm::scenario
