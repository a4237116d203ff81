#include "scenario/scenario.hpp"
#include "scenario/agent_command.hpp"
#include "scenario/key_access.hpp"
#include "scenario/yaml_input.hpp"
#include "scenario/yaml_read.hpp"
#include "scenario/yaml_text.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "common/assert.hpp"
#include "common/numbers.hpp"

namespace swarm::scenario {
namespace {

/// Reads one scenario tree into a Scenario, naming `origin` in every error.
Scenario read_tree(const FieldReader& r, const YAML::Node& root) {
  Scenario s;
  if (!root.IsDefined() || root.IsNull()) return s;
  check_known_keys(r, root);
  read_scalar_keys(r, root, s);
  for (const KeySpec& k : keys()) {
    if (k.type == KeyType::kList) list_codec(k).read(r, root, s);
  }
  validate(s, r.origin());
  return s;
}

/// Sets a dotted key in a YAML tree, the value read as YAML.
void apply_override(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError("--set: key '" + assignment + "': value '': expected key=value");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value = parse_yaml(text, "--set", key);
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  std::function<void(YAML::Node, std::size_t)> set = [&](YAML::Node node, std::size_t i) {
    if (parts[i].empty()) throw ScenarioError("--set: key '" + key + "': value '" + text + "': empty key part");
    if (i + 1 == parts.size()) {
      node[parts[i]] = value;
      return;
    }
    YAML::Node child = node[parts[i]];
    if (!child.IsDefined() || child.IsNull() || !child.IsMap()) {
      if (child.IsDefined() && !child.IsNull() && !child.IsMap()) {
        throw ScenarioError("--set: key '" + key + "': value '" + text + "': '" + parts[i] + "' is not a map");
      }
      node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child = node[parts[i]];
    }
    set(child, i + 1);
  };
  set(root, 0);
}

Scenario parse(YAML::Node root, const std::string& origin, const std::vector<std::string>& overrides) {
  if (!overrides.empty() && root.IsDefined() && !root.IsNull()) {
    // The file's own values are checked as the file gives them, before anything
    // overrides them: a bad `robots:` is the file's error even with --robots 5,
    // and a file whose root is not a map is named, not yaml-cpp's operator[].
    // Each scalar key on its own (type and bounds); what depends on several keys
    // (poses for robots, faults' ids) is checked once, on the merged tree.
    const FieldReader own(origin);
    check_known_keys(own, root);
    Scenario scratch;
    read_scalar_keys(own, root, scratch);
  }
  for (const auto& o : overrides) apply_override(root, o);
  return read_tree(FieldReader(overrides.empty() ? origin : origin + " (with --set)"), root);
}

}  // namespace

std::uint64_t derive_seed(std::uint64_t run_seed, std::uint64_t purpose, std::uint64_t robot) {
  auto splitmix = [](std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  };
  return splitmix(splitmix(splitmix(run_seed) ^ purpose) ^ (robot + 0x632be59bd9b4e019ULL));
}

std::string describe(const YAML::Node& n) {
  std::string raw;
  if (!n.IsDefined() || n.IsNull()) {
    raw = "null";
  } else if (n.IsScalar()) {
    raw = n.Scalar();
  } else {
    YAML::Emitter e;
    e << YAML::Flow << n;
    raw = e.c_str();
  }
  std::string out;
  for (char c : raw) {
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (static_cast<unsigned char>(c) < 0x20) out += '?';
    else out += c;
  }
  return out;
}

double Scenario::turn_rate_rad() const { return turn_rate_deg * kPi / 180.0; }

double Scenario::effective_start_radius() const {
  if (start_radius > 0) return start_radius;
  // Bodies cover at most ~30 % of the disc; at least R/2 so small swarms start close.
  const double packing = 2.0 * body_radius * std::sqrt(robots / 0.3);
  return std::max(comm_range / 2.0, packing);
}

Scenario load_text(const std::string& yaml_text, const std::string& origin,
                   const std::vector<std::string>& overrides) {
  return parse(parse_yaml(yaml_text, origin), origin, overrides);
}

Scenario load(const std::optional<std::string>& path, const std::vector<std::string>& overrides) {
  if (!path) return load_text("", "(defaults)", overrides);
  return load_text(read_input_file(*path, "scenario"), *path, overrides);
}

std::vector<Obstacle> thesis_gaps() {
  // Three discs of diameter 80, on the line 150 north, 80 apart edge to edge.
  std::vector<Obstacle> out;
  for (double x : {-160.0, 0.0, 160.0}) {
    Obstacle o;
    o.kind = Obstacle::Kind::kDisc;
    o.centre = {x, 150.0};
    o.radius = 40.0;
    out.push_back(o);
  }
  return out;
}

BetaMatrix Scenario::radial_matrix(RadialPreset preset, const std::array<int, 3>& betas) {
  const int own = betas[0], pref = betas[1], other = betas[2];
  switch (preset) {
    case RadialPreset::kTopologyB:
      // Chain 0 - 1 - 2: groups 0 and 2 prefer 1; 1 prefers both its chain neighbours [chosen].
      return BetaMatrix{{{own, pref, other}, {pref, own, pref}, {other, pref, own}}};
    case RadialPreset::kTopologyA:
    case RadialPreset::kCustom:
      break;
  }
  // Topology A: each group prefers the next one, cyclically (0 -> 1 -> 2 -> 0).
  return BetaMatrix{{{own, pref, other}, {other, own, pref}, {pref, other, own}}};
}

std::string to_yaml(const Scenario& s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  std::string open;  // the map being written ("noise"), or empty at the top
  for (const KeySpec& k : keys()) {
    if (k.name == "beta_matrix" && s.radial_preset != RadialPreset::kCustom) continue;  // resolved from the preset
    const auto dot = k.name.find('.');
    const std::string head(dot == std::string_view::npos ? std::string_view{} : k.name.substr(0, dot));
    if (head != open) {
      if (!open.empty()) e << YAML::EndMap;
      if (!head.empty()) e << YAML::Key << head << YAML::Value << YAML::BeginMap;
      open = head;
    }
    e << YAML::Key << std::string(dot == std::string_view::npos ? k.name : k.name.substr(dot + 1)) << YAML::Value;
    if (k.type == KeyType::kList) list_codec(k).emit(e, s);
    else emit_scalar(e, k, s);
  }
  if (!open.empty()) e << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

const Scenario& defaults() {
  static const Scenario d{};
  return d;
}

namespace {

/// The first rule of validate() that `s` breaks, as (key, why); empty key: none.
std::pair<std::string, std::string> first_problem(const Scenario& s) {
  for (const KeySpec& k : keys()) {
    if (k.type == KeyType::kList) continue;
    if (auto why = scalar_problem(k, s)) return {std::string(k.name), *why};
  }
  for (const KeySpec& k : keys()) {
    if (k.type != KeyType::kList) continue;
    if (auto why = list_codec(k).check(s)) return {std::string(k.name), *why};
  }
  if (s.ir_range < 2 * s.body_radius) return {"ir_range", "must be at least 2 x body_radius (sensors reach from the body's edge)"};
  if (s.comm_range <= 2 * s.body_radius) return {"comm_range", "must exceed 2 x body_radius"};
  if (s.clock.max_steps >= s.cadence) return {"readings.clock_perturbation_steps", "must be below cadence"};
  if (s.pose_interval % s.check_interval != 0 && s.pose_interval % s.sample_interval != 0) {
    return {"pose_interval", "must be a multiple of check_interval or sample_interval (poses come with the world's snapshots)"};
  }
  if (s.speed_ratio != 0.0 && std::abs(s.speed_ratio) < 1.0) {
    return {"speed_ratio", "expected 0 or |s| >= 1 (the faster robots move at the nominal speed)"};
  }
  const Evolution& e = s.evolution;
  if (e.speed_min > e.speed_max) return {"evolution.speed_min", "must not exceed evolution.speed_max"};
  if (e.beta_min > e.beta_max) return {"evolution.beta_min", "must not exceed evolution.beta_max"};
  // The wheels must stay below the world's 1 unit per step.
  if (s.algorithm == Algorithm::kEvolution && s.speed * e.speed_max > 1.0) {
    return {"evolution.speed_max", "speed x speed_max exceeds 1 unit per step"};
  }
  if (s.readings.timeout_steps > 0 && s.readings.timeout_steps < s.cadence) {
    return {"readings.timeout_steps", "expected 0 or at least cadence (a neighbour heard once per cadence)"};
  }
  return {};
}

/// The value of a key of `s` as one line of text.
std::string value_text(const Scenario& s, const std::string& key) {
  if (const KeySpec* k = find_key(key)) {
    if (auto text = scalar_text(*k, s)) return *text;
  }
  // A list: its written form.
  YAML::Emitter e;
  e << YAML::Flow;
  if (const KeySpec* k = find_key(key)) list_codec(*k).emit(e, s);
  return describe(YAML::Load(e.c_str()));
}

}  // namespace

void validate(const Scenario& s, const std::string& origin) {
  const auto [key, why] = first_problem(s);
  if (key.empty()) return;
  throw ScenarioError(origin + ": key '" + key + "': value '" + value_text(s, key) + "': " + why);
}

// The choice names are the rows' (keys.hpp), in the order of each enum.
const char* to_string(Mode m) { return choice_text(typeid(m), static_cast<int>(m)); }
const char* to_string(Algorithm a) { return choice_text(typeid(a), static_cast<int>(a)); }
const char* to_string(RadialPreset p) { return choice_text(typeid(p), static_cast<int>(p)); }
const char* to_string(BackTurn b) { return choice_text(typeid(b), static_cast<int>(b)); }
const char* to_string(ActuatorNoise a) { return choice_text(typeid(a), static_cast<int>(a)); }
const char* to_string(MessageLoss m) { return choice_text(typeid(m), static_cast<int>(m)); }

}  // namespace swarm::scenario
