// Where each key of the table (keys.hpp) lives in a Scenario: the generic
// reading, writing and checking of the scalar keys, and the codecs of the
// list keys (internal to deploy/scenario).
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <string_view>
#include <typeinfo>

#include "scenario/scenario.hpp"
#include "scenario/yaml_read.hpp"

namespace swarm::scenario {

/// A list key's own code, named by its row (scenario.cpp, namespace codecs).
struct ListCodec {
  /// Reads the key out of the whole tree `root` (where it may be absent).
  void (*read)(const FieldReader& r, const YAML::Node& root, Scenario& s);
  /// Emits the value (after YAML::Key and the name).
  void (*emit)(YAML::Emitter& e, const Scenario& s);
  /// Why the value is bad, or nothing (validate()).
  std::optional<std::string> (*check)(const Scenario& s);
};

namespace codecs {
#define SWARM_DECLARE_CODEC(name, type, def, lo, hi, choices, member, codec, doc, def_text, \
                            follows, alias)                                                 \
  extern const ListCodec codec;
SWARM_SCENARIO_KEYS(SWARM_DECLARE_CODEC)
#undef SWARM_DECLARE_CODEC
}  // namespace codecs

/// The codec of a list key.
const ListCodec& list_codec(const KeySpec& k);

/// The name of choice `index` of the choice key whose member is of enum `type` ("?" if none).
const char* choice_text(const std::type_info& type, int index);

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

/// True for a key of the table whose row binds a scalar to a member, or a
/// list to a codec (checked by keys_test).
bool has_binding(std::string_view name);

}  // namespace swarm::scenario
