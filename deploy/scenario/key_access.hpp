// Where each scalar key of the table (keys.hpp) lives in a Scenario, and the
// generic reading, writing and checking of those keys (internal to
// deploy/scenario).
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <string_view>

#include "scenario/scenario.hpp"
#include "scenario/yaml_read.hpp"

namespace swarm::scenario {

/// The shortest text that reads back as the same double ("0.1", not
/// "0.10000000000000001"; std::to_chars).
std::string shortest(double v);

/// "a, b or c" from "a|b|c".
std::string choice_list(std::string_view choices);

/// The name of choice `index` of a key ("?" when out of range).
std::string choice_name(const KeySpec& k, int index);

/// The node of a dotted key in a tree (undefined when absent).
YAML::Node node_at(const YAML::Node& root, std::string_view dotted);

/// Every map of the tree holds only keys of the table (or their aliases).
void check_known_keys(const FieldReader& r, const YAML::Node& root);

/// Reads every scalar key present (or its alias), applies `follows` defaults.
void read_scalar_keys(const FieldReader& r, const YAML::Node& root, Scenario& s);

/// Emits the value of a scalar key (after YAML::Key and the name).
void emit_scalar(YAML::Emitter& e, const KeySpec& k, const Scenario& s);

/// The value of a scalar key as text (for error lines), or nothing if `k` is a list.
std::optional<std::string> scalar_text(const KeySpec& k, const Scenario& s);

/// Why the value of a scalar key is out of its bounds / choices, or nothing.
std::optional<std::string> scalar_problem(const KeySpec& k, const Scenario& s);

/// True for every scalar key with a place in Scenario (the table and the
/// bindings agree; checked by scenario_test).
bool has_binding(std::string_view name);

}  // namespace swarm::scenario
