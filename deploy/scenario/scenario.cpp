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
class Reader : public FieldReader {
 public:
  using FieldReader::FieldReader;

  Scenario read(const YAML::Node& root) const;

 private:
  void read_initial_poses(const YAML::Node& n, Scenario& s) const;
  void read_obstacles(const YAML::Node& n, Scenario& s) const;
  Obstacle read_polygon(const std::string& key, const YAML::Node& p) const;
  void read_faults(const YAML::Node& n, Scenario& s) const;
  /// group_betas, radial_betas, beta_matrix (and radial_preset custom), evolution.genome (SPEC.md 2.2).
  void read_algorithm_lists(const YAML::Node& root, Scenario& s) const;
};

Scenario Reader::read(const YAML::Node& root) const {
  Scenario s;
  if (!root.IsDefined() || root.IsNull()) return s;
  check_known_keys(*this, root);
  read_scalar_keys(*this, root, s);
  if (auto n = root["initial_poses"]) read_initial_poses(n, s);
  if (auto n = root["obstacles"]) read_obstacles(n, s);
  read_algorithm_lists(root, s);
  if (auto n = root["faults"]) read_faults(n, s);
  if (auto n = root["agent_command"]) s.agent_command = read_agent_command(*this, n);
  validate(s, origin_);
  return s;
}

void Reader::read_initial_poses(const YAML::Node& n, Scenario& s) const {
  if (!n.IsSequence()) fail("initial_poses", n, "expected a list of [x, y, theta_degrees]");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto key = "initial_poses[" + std::to_string(i) + "]";
    const auto p = n[i];
    if (!p.IsSequence() || p.size() != 3) fail(key, p, "expected [x, y, theta_degrees]");
    InitialPose pose;
    pose.x = real(key, p[0], -1e9, 1e9);
    pose.y = real(key, p[1], -1e9, 1e9);
    pose.theta_rad = real(key, p[2], -1e6, 1e6) * kPi / 180.0;
    s.initial_poses.push_back(pose);
  }
  if (!s.initial_poses.empty() && static_cast<int>(s.initial_poses.size()) != s.robots) {
    fail("initial_poses", n,
         "has " + std::to_string(s.initial_poses.size()) + " poses for " + std::to_string(s.robots) + " robots");
  }
}

void Reader::read_obstacles(const YAML::Node& n, Scenario& s) const {
  if (n.IsScalar()) {
    if (n.Scalar() != "thesis_gaps") fail("obstacles", n, "expected a list or the name thesis_gaps");
    // Three discs of diameter 80, on the line 150 north, 80 apart edge to edge (SPEC.md 3).
    for (double x : {-160.0, 0.0, 160.0}) {
      Obstacle o;
      o.kind = Obstacle::Kind::kDisc;
      o.centre = {x, 150.0};
      o.radius = 40.0;
      s.obstacles.push_back(o);
    }
    return;
  }
  if (!n.IsSequence()) fail("obstacles", n, "expected a list or the name thesis_gaps");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto key = "obstacles[" + std::to_string(i) + "]";
    const auto o = n[i];
    if (!o.IsMap()) fail(key, o, "expected {disc: [x, y, r]} or {polygon: [[x, y], ...]}");
    if (o["disc"] && o.size() == 1) {
      const auto d = o["disc"];
      if (!d.IsSequence() || d.size() != 3) fail(key + ".disc", d, "expected [x, y, radius]");
      Obstacle ob;
      ob.kind = Obstacle::Kind::kDisc;
      ob.centre = {real(key + ".disc", d[0], -1e9, 1e9), real(key + ".disc", d[1], -1e9, 1e9)};
      ob.radius = real(key + ".disc", d[2], 1e-6, 1e9);
      s.obstacles.push_back(ob);
    } else if (o["polygon"] && o.size() == 1) {
      s.obstacles.push_back(read_polygon(key + ".polygon", o["polygon"]));
    } else {
      fail(key, o, "expected {disc: [x, y, r]} or {polygon: [[x, y], ...]}");
    }
  }
}

Obstacle Reader::read_polygon(const std::string& key, const YAML::Node& p) const {
  if (!p.IsSequence() || p.size() < 3) fail(key, p, "expected at least 3 [x, y] vertices");
  Obstacle ob;
  ob.kind = Obstacle::Kind::kPolygon;
  for (const auto& v : p) {
    if (!v.IsSequence() || v.size() != 2) fail(key, v, "expected [x, y]");
    ob.vertices.emplace_back(real(key, v[0], -1e9, 1e9), real(key, v[1], -1e9, 1e9));
  }
  // Orientation: make it counter-clockwise; reject non-convex shapes.
  double area2 = 0.0;
  for (std::size_t k = 0; k < ob.vertices.size(); ++k) {
    const auto& a = ob.vertices[k];
    const auto& b = ob.vertices[(k + 1) % ob.vertices.size()];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  if (std::abs(area2) < 1e-9) fail(key, p, "polygon has no area");
  if (area2 < 0) std::reverse(ob.vertices.begin(), ob.vertices.end());
  const auto m = ob.vertices.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Eigen::Vector2d e1 = ob.vertices[(k + 1) % m] - ob.vertices[k];
    const Eigen::Vector2d e2 = ob.vertices[(k + 2) % m] - ob.vertices[(k + 1) % m];
    if (e1.x() * e2.y() - e1.y() * e2.x() < -1e-12) fail(key, p, "polygon must be convex");
  }
  if (m > 8) fail(key, p, "at most 8 vertices (Box2D)");
  Eigen::Vector2d c{0, 0};
  for (const auto& v : ob.vertices) c += v;
  ob.centre = c / static_cast<double>(m);
  return ob;
}

void Reader::read_faults(const YAML::Node& n, Scenario& s) const {
  if (!n.IsSequence()) fail("faults", n, "expected a list of entries such as {at: 2000, kind: loss, p: 0.5}");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string key = "faults[" + std::to_string(i) + "]";
    Fault f = parse_fault(n[i], origin_, key, s.robots, static_cast<int>(i), false);
    if (!ids.insert(f.id).second) fail(key + ".id", YAML::Node(f.id), "two entries have this id");
    s.faults.push_back(std::move(f));
  }
}

void Reader::read_algorithm_lists(const YAML::Node& root, Scenario& s) const {
  const auto max_beta = static_cast<int64_t>(key_spec("group_betas").hi);
  if (auto n = root["group_betas"]) {
    if (!n.IsSequence() || n.size() < 1 || n.size() > 3) {
      fail("group_betas", n, "expected a list of 1 to 3 betas, e.g. [7, 3, 1] or [7, 1]");
    }
    s.group_betas.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      s.group_betas.push_back(static_cast<int>(integer("group_betas[" + std::to_string(i) + "]", n[i], 0, max_beta)));
    }
  }
  if (auto n = root["radial_betas"]) {
    if (!n.IsSequence() || n.size() != 3) fail("radial_betas", n, "expected [own, preferred, other], e.g. [7, 3, 1]");
    for (std::size_t i = 0; i < 3; ++i) {
      s.radial_betas[i] = static_cast<int>(integer("radial_betas[" + std::to_string(i) + "]", n[i], 0, max_beta));
    }
  }
  const YAML::Node preset = root["radial_preset"];
  const YAML::Node matrix = root["beta_matrix"];
  if (!preset && matrix) s.radial_preset = RadialPreset::kCustom;  // a matrix alone means a custom one
  if (matrix) {
    if (s.radial_preset != RadialPreset::kCustom) {
      fail("beta_matrix", matrix, std::string("conflicts with radial_preset ") + to_string(s.radial_preset) +
                                      " (set radial_preset: custom, or drop beta_matrix)");
    }
    if (!matrix.IsSequence() || matrix.size() != 3) {
      fail("beta_matrix", matrix, "expected 3 rows [[b00, b01, b02], [b10, b11, b12], [b20, b21, b22]]");
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const auto row = matrix[i];
      const auto key = "beta_matrix[" + std::to_string(i) + "]";
      if (!row.IsSequence() || row.size() != 3) fail(key, row, "expected a row of 3 betas");
      for (std::size_t j = 0; j < 3; ++j) {
        s.beta_matrix[i][j] = static_cast<int>(integer(key + "[" + std::to_string(j) + "]", row[j], 0, max_beta));
      }
    }
  } else if (s.radial_preset == RadialPreset::kCustom) {
    fail("radial_preset", preset, "custom needs a beta_matrix");
  }
  if (s.radial_preset != RadialPreset::kCustom) s.beta_matrix = Scenario::radial_matrix(s.radial_preset, s.radial_betas);
  if (auto g = node_at(root, "evolution.genome")) {
    if (!g.IsSequence()) fail("evolution.genome", g, "expected a list of integers 0..100");
    if (g.size() > 100000) fail("evolution.genome", g, "longer than 100000 bases");
    s.evolution.genome.clear();
    for (std::size_t i = 0; i < g.size(); ++i) {
      s.evolution.genome.push_back(static_cast<int>(integer("evolution.genome[" + std::to_string(i) + "]", g[i], 0, 100)));
    }
  }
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
  for (const auto& o : overrides) apply_override(root, o);
  return Reader(overrides.empty() ? origin : origin + " (with --set)").read(root);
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

const char* to_string(Mode m) { return m == Mode::kLockstep ? "lockstep" : "realtime"; }

const char* to_string(Algorithm a) {
  switch (a) {
    case Algorithm::kBasic: return "basic";
    case Algorithm::kAlpha: return "alpha";
    case Algorithm::kBeta: return "beta";
    case Algorithm::kLocalisation: return "localisation";
    case Algorithm::kTaxis: return "taxis";
    case Algorithm::kConcentric: return "concentric";
    case Algorithm::kRadial: return "radial";
    case Algorithm::kAxis: return "axis";
    case Algorithm::kEvolution: return "evolution";
  }
  return "?";
}

const char* to_string(RadialPreset p) {
  switch (p) {
    case RadialPreset::kTopologyA: return "topology_a";
    case RadialPreset::kTopologyB: return "topology_b";
    case RadialPreset::kCustom: return "custom";
  }
  return "?";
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

namespace {

/// Writes the value of a list key (after YAML::Key and its name).
void emit_list(YAML::Emitter& e, std::string_view name, const Scenario& s) {
  if (name == "initial_poses") {
    e << YAML::BeginSeq;
    for (const auto& p : s.initial_poses) {
      e << YAML::Flow << YAML::BeginSeq << shortest(p.x) << shortest(p.y) << shortest(p.theta_rad * 180.0 / kPi)
        << YAML::EndSeq;
    }
    e << YAML::EndSeq;
  } else if (name == "obstacles") {
    e << YAML::BeginSeq;
    for (const auto& o : s.obstacles) {
      e << YAML::BeginMap;
      if (o.kind == Obstacle::Kind::kDisc) {
        e << YAML::Key << "disc" << YAML::Value << YAML::Flow << YAML::BeginSeq << shortest(o.centre.x())
          << shortest(o.centre.y()) << shortest(o.radius) << YAML::EndSeq;
      } else {
        e << YAML::Key << "polygon" << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (const auto& v : o.vertices) e << YAML::Flow << YAML::BeginSeq << shortest(v.x()) << shortest(v.y()) << YAML::EndSeq;
        e << YAML::EndSeq;
      }
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  } else if (name == "faults") {
    e << YAML::BeginSeq;
    for (const auto& f : s.faults) e << YAML::Load(f.yaml);
    e << YAML::EndSeq;
  } else if (name == "group_betas") {
    e << YAML::Flow << s.group_betas;
  } else if (name == "radial_betas") {
    e << YAML::Flow << YAML::BeginSeq << s.radial_betas[0] << s.radial_betas[1] << s.radial_betas[2] << YAML::EndSeq;
  } else if (name == "beta_matrix") {
    e << YAML::Flow << YAML::BeginSeq;
    for (const auto& row : s.beta_matrix) e << YAML::Flow << YAML::BeginSeq << row[0] << row[1] << row[2] << YAML::EndSeq;
    e << YAML::EndSeq;
  } else if (name == "evolution.genome") {
    e << YAML::Flow << s.evolution.genome;
  } else if (name == "agent_command") {
    e << YAML::Flow << s.agent_command;
  } else {
    SWARM_ASSERT(false && "a list key without a writer");
  }
}

}  // namespace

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
    if (k.type == KeyType::kList) emit_list(e, k.name, s);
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
  const auto max_beta = static_cast<int>(key_spec("group_betas").hi);
  auto beta_ok = [&](int b) { return b >= 0 && b <= max_beta; };
  const std::string beta_range = "out of range [0, " + std::to_string(max_beta) + "]";
  if (!s.initial_poses.empty() && static_cast<int>(s.initial_poses.size()) != s.robots) {
    return {"initial_poses", "has " + std::to_string(s.initial_poses.size()) + " poses for " +
                                 std::to_string(s.robots) + " robots"};
  }
  for (const auto& p : s.initial_poses) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta_rad)) return {"initial_poses", "not finite"};
  }
  if (s.group_betas.empty() || s.group_betas.size() > 3) return {"group_betas", "expected a list of 1 to 3 betas"};
  for (int b : s.group_betas) {
    if (!beta_ok(b)) return {"group_betas", beta_range};
  }
  for (int b : s.radial_betas) {
    if (!beta_ok(b)) return {"radial_betas", beta_range};
  }
  for (const auto& row : s.beta_matrix) {
    for (int b : row) {
      if (!beta_ok(b)) return {"beta_matrix", beta_range};
    }
  }
  if (s.radial_preset != RadialPreset::kCustom && s.beta_matrix != Scenario::radial_matrix(s.radial_preset, s.radial_betas)) {
    return {"beta_matrix", std::string("conflicts with radial_preset ") + to_string(s.radial_preset) +
                               " (set radial_preset: custom, or drop beta_matrix)"};
  }
  if (s.evolution.genome.size() > 100000) return {"evolution.genome", "longer than 100000 bases"};
  for (int g : s.evolution.genome) {
    if (g < 0 || g > 100) return {"evolution.genome", "expected integers 0..100"};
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
  if (key == "beta_matrix") emit_list(e, key, s);
  else if (find_key(key) != nullptr) emit_list(e, key, s);
  return describe(YAML::Load(e.c_str()));
}

}  // namespace

void validate(const Scenario& s, const std::string& origin) {
  const auto [key, why] = first_problem(s);
  if (key.empty()) return;
  throw ScenarioError(origin + ": key '" + key + "': value '" + value_text(s, key) + "': " + why);
}

const char* to_string(BackTurn b) { return b == BackTurn::kCcw ? "ccw" : "random"; }
const char* to_string(ActuatorNoise a) { return a == ActuatorNoise::kPerStep ? "per_step" : "per_manoeuvre"; }
const char* to_string(MessageLoss m) { return m == MessageLoss::kPerDelivery ? "per_delivery" : "per_broadcast"; }

}  // namespace swarm::scenario
