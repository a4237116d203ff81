#include "scenario/scenario.hpp"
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

namespace swarm::scenario {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Reads one scenario tree into a Scenario, naming `origin` in every error.
class Reader : public FieldReader {
 public:
  using FieldReader::FieldReader;

  Scenario read(const YAML::Node& root) const;

 private:
  /// group_betas, radial_*, beta_matrix, speed_ratio, evolution.* (SPEC.md 2.2).
  void read_algorithm_keys(const YAML::Node& root, Scenario& s) const;
};

Scenario Reader::read(const YAML::Node& root) const {
  Scenario s;
  if (!root.IsDefined() || root.IsNull()) return s;
  static const std::set<std::string> kTop = {
      "robots", "steps", "seed", "mode", "step_ms", "time_scale", "answer_timeout", "algorithm", "alpha", "beta",
      "cadence", "comm_range", "ir_range", "body_radius", "speed", "turn_rate", "reverse_steps",
      "coherence_cadences", "sample_interval", "check_interval", "start_radius", "noise", "clock",
      "initial_poses", "beacon", "obstacles", "faults", "wake_every_step", "group_betas", "radial_preset",
      "radial_betas", "beta_matrix", "speed_ratio", "evolution", "view"};
  map_keys("", root, kTop);

  auto get = [&](const char* k) { return root[k]; };
  if (auto n = get("robots")) s.robots = static_cast<int>(integer("robots", n, 1, 5000));
  if (auto n = get("steps")) s.steps = integer("steps", n, 1, int64_t{1} << 40);
  if (auto n = get("seed")) s.seed = static_cast<uint64_t>(integer("seed", n, 0, int64_t{1} << 62));
  if (auto n = get("mode")) {
    auto v = scalar<std::string>("mode", n, "a string");
    if (v == "lockstep") s.mode = Mode::kLockstep;
    else if (v == "realtime") s.mode = Mode::kRealtime;
    else fail("mode", n, "expected lockstep or realtime");
  }
  if (auto n = get("step_ms")) s.step_ms = real("step_ms", n, 0.01, 10000.0);
  if (auto n = get("time_scale")) s.time_scale = real("time_scale", n, 0.001, 1000.0);
  if (auto n = get("answer_timeout")) s.answer_timeout = real("answer_timeout", n, 0.1, 1e6);
  if (auto n = get("algorithm")) {
    auto v = scalar<std::string>("algorithm", n, "a string");
    if (v == "basic") s.algorithm = Algorithm::kBasic;
    else if (v == "alpha") s.algorithm = Algorithm::kAlpha;
    else if (v == "beta") s.algorithm = Algorithm::kBeta;
    else if (v == "localisation") s.algorithm = Algorithm::kLocalisation;
    else if (v == "taxis") s.algorithm = Algorithm::kTaxis;
    else if (v == "concentric") s.algorithm = Algorithm::kConcentric;
    else if (v == "radial") s.algorithm = Algorithm::kRadial;
    else if (v == "axis") s.algorithm = Algorithm::kAxis;
    else if (v == "evolution") s.algorithm = Algorithm::kEvolution;
    else fail("algorithm", n, "expected basic, alpha, beta, localisation, taxis, concentric, radial, axis or evolution");
  }
  if (auto n = get("alpha")) s.alpha = static_cast<int>(integer("alpha", n, 0, 10000));
  if (auto n = get("beta")) s.beta = static_cast<int>(integer("beta", n, 0, 10000));
  if (auto n = get("cadence")) s.cadence = static_cast<int>(integer("cadence", n, 1, 1000000));
  if (auto n = get("comm_range")) s.comm_range = real("comm_range", n, 1e-3, 1e6);
  if (auto n = get("ir_range")) s.ir_range = real("ir_range", n, 0.0, 1e6);
  if (auto n = get("body_radius")) s.body_radius = real("body_radius", n, 1e-3, 1e4);
  if (auto n = get("speed")) s.speed = real("speed", n, 0.0, 1.0);
  if (auto n = get("turn_rate")) s.turn_rate_deg = real("turn_rate", n, 1e-3, 90.0);
  if (auto n = get("reverse_steps")) s.reverse_steps = static_cast<int>(integer("reverse_steps", n, 0, 1000000));
  if (auto n = get("coherence_cadences")) s.coherence_cadences = static_cast<int>(integer("coherence_cadences", n, 1, 1000000));
  if (auto n = get("sample_interval")) s.sample_interval = integer("sample_interval", n, 1, int64_t{1} << 40);
  if (auto n = get("check_interval")) s.check_interval = integer("check_interval", n, 1, int64_t{1} << 40);
  if (auto n = get("start_radius")) s.start_radius = real("start_radius", n, 0.0, 1e6);
  if (auto n = get("wake_every_step")) s.wake_every_step = boolean("wake_every_step", n);

  if (auto n = get("noise")) {
    map_keys("noise", n, {"level", "message_loss", "ir", "light", "actuator"});
    if (n["level"]) s.noise.level = real("noise.level", n["level"], 0.0, 1.0);
    s.noise.message_loss = n["message_loss"] ? real("noise.message_loss", n["message_loss"], 0.0, 1.0) : s.noise.level;
    s.noise.light = n["light"] ? real("noise.light", n["light"], 0.0, 1.0) : s.noise.level;
    s.noise.actuator = n["actuator"] ? real("noise.actuator", n["actuator"], 0.0, 1.0) : s.noise.level;
    // IR false readings stay off unless set (SPEC.md 2.3).
    s.noise.ir = n["ir"] ? real("noise.ir", n["ir"], 0.0, 1.0) : 0.0;
  }
  if (auto n = get("clock")) {
    map_keys("clock", n, {"probability", "max_steps"});
    if (n["probability"]) s.clock.probability = real("clock.probability", n["probability"], 0.0, 1.0);
    if (n["max_steps"]) s.clock.max_steps = static_cast<int>(integer("clock.max_steps", n["max_steps"], 0, 1000000));
  }
  if (auto n = get("view")) {  // swarm view's pose stream (world_server/dds/view_stream.hpp)
    map_keys("view", n, {"pose_interval"});
    if (n["pose_interval"]) s.view_pose_interval = integer("view.pose_interval", n["pose_interval"], 1, int64_t{1} << 40);
  }
  if (auto n = get("beacon")) {
    map_keys("beacon", n, {"enabled", "x", "y"});
    if (n["enabled"]) s.beacon.enabled = boolean("beacon.enabled", n["enabled"]);
    if (n["x"]) s.beacon.x = real("beacon.x", n["x"], -1e9, 1e9);
    if (n["y"]) s.beacon.y = real("beacon.y", n["y"], -1e9, 1e9);
  }
  if (auto n = get("initial_poses")) {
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
  }
  if (auto n = get("obstacles")) {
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
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) {
        const auto key = "obstacles[" + std::to_string(i) + "]";
        const auto o = n[i];
        if (!o.IsMap()) fail(key, o, "expected {disc: [x, y, r]} or {polygon: [[x, y], ...]}");
        Obstacle ob;
        if (o["disc"] && o.size() == 1) {
          const auto d = o["disc"];
          if (!d.IsSequence() || d.size() != 3) fail(key + ".disc", d, "expected [x, y, radius]");
          ob.kind = Obstacle::Kind::kDisc;
          ob.centre = {real(key + ".disc", d[0], -1e9, 1e9), real(key + ".disc", d[1], -1e9, 1e9)};
          ob.radius = real(key + ".disc", d[2], 1e-6, 1e9);
        } else if (o["polygon"] && o.size() == 1) {
          const auto p = o["polygon"];
          if (!p.IsSequence() || p.size() < 3) fail(key + ".polygon", p, "expected at least 3 [x, y] vertices");
          ob.kind = Obstacle::Kind::kPolygon;
          for (const auto& v : p) {
            if (!v.IsSequence() || v.size() != 2) fail(key + ".polygon", v, "expected [x, y]");
            ob.vertices.emplace_back(real(key + ".polygon", v[0], -1e9, 1e9), real(key + ".polygon", v[1], -1e9, 1e9));
          }
          // Orientation: make it counter-clockwise; reject non-convex shapes.
          double area2 = 0.0;
          for (std::size_t k = 0; k < ob.vertices.size(); ++k) {
            const auto& a = ob.vertices[k];
            const auto& b = ob.vertices[(k + 1) % ob.vertices.size()];
            area2 += a.x() * b.y() - b.x() * a.y();
          }
          if (std::abs(area2) < 1e-9) fail(key + ".polygon", p, "polygon has no area");
          if (area2 < 0) std::reverse(ob.vertices.begin(), ob.vertices.end());
          const auto m = ob.vertices.size();
          for (std::size_t k = 0; k < m; ++k) {
            const Eigen::Vector2d e1 = ob.vertices[(k + 1) % m] - ob.vertices[k];
            const Eigen::Vector2d e2 = ob.vertices[(k + 2) % m] - ob.vertices[(k + 1) % m];
            if (e1.x() * e2.y() - e1.y() * e2.x() < -1e-12) fail(key + ".polygon", p, "polygon must be convex");
          }
          if (m > 8) fail(key + ".polygon", p, "at most 8 vertices (Box2D)");
          Eigen::Vector2d c{0, 0};
          for (const auto& v : ob.vertices) c += v;
          ob.centre = c / static_cast<double>(m);
        } else {
          fail(key, o, "expected {disc: [x, y, r]} or {polygon: [[x, y], ...]}");
        }
        s.obstacles.push_back(ob);
      }
    } else {
      fail("obstacles", n, "expected a list or the name thesis_gaps");
    }
  }
  read_algorithm_keys(root, s);
  if (auto n = get("faults")) {
    if (!n.IsSequence()) fail("faults", n, "expected a list of entries such as {at: 2000, kind: loss, p: 0.5}");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string key = "faults[" + std::to_string(i) + "]";
      Fault f = parse_fault(n[i], origin_, key, s.robots, static_cast<int>(i), false);
      if (!ids.insert(f.id).second) fail(key + ".id", YAML::Node(f.id), "two entries have this id");
      s.faults.push_back(std::move(f));
    }
  }

  // Cross-field checks.
  if (!s.initial_poses.empty() && static_cast<int>(s.initial_poses.size()) != s.robots) {
    fail("initial_poses", root["initial_poses"],
         "has " + std::to_string(s.initial_poses.size()) + " poses for " + std::to_string(s.robots) + " robots");
  }
  if (s.ir_range < 2 * s.body_radius) {
    fail("ir_range", root["ir_range"] ? root["ir_range"] : YAML::Node(s.ir_range),
         "must be at least 2 x body_radius (sensors reach from the body's edge)");
  }
  if (s.comm_range <= 2 * s.body_radius) {
    fail("comm_range", root["comm_range"] ? root["comm_range"] : YAML::Node(s.comm_range),
         "must exceed 2 x body_radius");
  }
  if (s.clock.max_steps >= s.cadence) {
    fail("clock.max_steps", YAML::Node(s.clock.max_steps), "must be below cadence");
  }
  return s;
}

void Reader::read_algorithm_keys(const YAML::Node& root, Scenario& s) const {
  constexpr int64_t kMaxBeta = 10000;
  if (auto n = root["group_betas"]) {
    if (!n.IsSequence() || n.size() < 1 || n.size() > 3) {
      fail("group_betas", n, "expected a list of 1 to 3 betas, e.g. [7, 3, 1] or [7, 1]");
    }
    s.group_betas.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      s.group_betas.push_back(static_cast<int>(integer("group_betas[" + std::to_string(i) + "]", n[i], 0, kMaxBeta)));
    }
  }
  if (auto n = root["radial_betas"]) {
    if (!n.IsSequence() || n.size() != 3) fail("radial_betas", n, "expected [own, preferred, other], e.g. [7, 3, 1]");
    for (std::size_t i = 0; i < 3; ++i) {
      s.radial_betas[i] = static_cast<int>(integer("radial_betas[" + std::to_string(i) + "]", n[i], 0, kMaxBeta));
    }
  }
  const YAML::Node preset = root["radial_preset"];
  const YAML::Node matrix = root["beta_matrix"];
  if (preset) {
    const auto v = scalar<std::string>("radial_preset", preset, "a string");
    if (v == "topology_a") s.radial_preset = RadialPreset::kTopologyA;
    else if (v == "topology_b") s.radial_preset = RadialPreset::kTopologyB;
    else if (v == "custom") s.radial_preset = RadialPreset::kCustom;
    else fail("radial_preset", preset, "expected topology_a, topology_b or custom");
  } else if (matrix) {
    s.radial_preset = RadialPreset::kCustom;  // a matrix alone means a custom one
  }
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
        s.beta_matrix[i][j] = static_cast<int>(integer(key + "[" + std::to_string(j) + "]", row[j], 0, kMaxBeta));
      }
    }
  } else if (s.radial_preset == RadialPreset::kCustom) {
    fail("radial_preset", preset, "custom needs a beta_matrix");
  }
  if (s.radial_preset != RadialPreset::kCustom) s.beta_matrix = Scenario::radial_matrix(s.radial_preset, s.radial_betas);
  if (auto n = root["speed_ratio"]) {
    s.speed_ratio = real("speed_ratio", n, -1e6, 1e6);
    if (s.speed_ratio != 0.0 && std::abs(s.speed_ratio) < 1.0) {
      fail("speed_ratio", n, "expected 0 or |s| >= 1 (the faster robots move at the nominal speed)");
    }
  }
  if (auto n = root["evolution"]) {
    map_keys("evolution", n,
             {"genome", "tf_count", "promoter_threshold", "max_genes", "expression_rate", "decay",
              "diffusion_threshold", "diffusion_fraction", "switch_threshold", "speed_step", "speed_min",
              "speed_max", "beta_step", "beta_min", "beta_max"});
    Evolution& e = s.evolution;
    if (auto g = n["genome"]) {
      if (!g.IsSequence()) fail("evolution.genome", g, "expected a list of integers 0..100");
      if (g.size() > 100000) fail("evolution.genome", g, "longer than 100000 bases");
      e.genome.clear();
      for (std::size_t i = 0; i < g.size(); ++i) {
        e.genome.push_back(static_cast<int>(integer("evolution.genome[" + std::to_string(i) + "]", g[i], 0, 100)));
      }
    }
    auto ireal = [&](const char* k, double& v, double lo, double hi) {
      if (auto x = n[k]) v = real(std::string("evolution.") + k, x, lo, hi);
    };
    auto iint = [&](const char* k, int& v, int64_t lo, int64_t hi) {
      if (auto x = n[k]) v = static_cast<int>(integer(std::string("evolution.") + k, x, lo, hi));
    };
    iint("tf_count", e.tf_count, 6, 100);
    iint("promoter_threshold", e.promoter_threshold, 0, 101);
    iint("max_genes", e.max_genes, 0, 100000);
    ireal("expression_rate", e.expression_rate, 0.0, 1e3);
    ireal("decay", e.decay, 0.0, 1.0);
    ireal("diffusion_threshold", e.diffusion_threshold, 0.0, 1.0);
    ireal("diffusion_fraction", e.diffusion_fraction, 0.0, 1.0);
    ireal("switch_threshold", e.switch_threshold, 0.0, 1.0);
    ireal("speed_step", e.speed_step, 0.0, 1e3);
    ireal("speed_min", e.speed_min, 0.0, 1e3);
    ireal("speed_max", e.speed_max, 0.0, 1e3);
    ireal("beta_step", e.beta_step, 0.0, 1e4);
    ireal("beta_min", e.beta_min, 0.0, 1e4);
    ireal("beta_max", e.beta_max, 0.0, 1e4);
    if (e.speed_min > e.speed_max) fail("evolution.speed_min", n["speed_min"] ? n["speed_min"] : YAML::Node(e.speed_min), "must not exceed evolution.speed_max");
    if (e.beta_min > e.beta_max) fail("evolution.beta_min", n["beta_min"] ? n["beta_min"] : YAML::Node(e.beta_min), "must not exceed evolution.beta_max");
  }
  if (s.algorithm == Algorithm::kEvolution) {
    // The wheels must stay below the world's 1 unit per step.
    if (s.speed * s.evolution.speed_max > 1.0) {
      fail("evolution.speed_max", YAML::Node(s.evolution.speed_max), "speed x speed_max exceeds 1 unit per step");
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

std::string to_yaml(const Scenario& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "robots" << YAML::Value << s.robots;
  e << YAML::Key << "steps" << YAML::Value << s.steps;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  e << YAML::Key << "mode" << YAML::Value << to_string(s.mode);
  e << YAML::Key << "step_ms" << YAML::Value << s.step_ms;
  e << YAML::Key << "time_scale" << YAML::Value << s.time_scale;
  e << YAML::Key << "answer_timeout" << YAML::Value << s.answer_timeout;
  e << YAML::Key << "algorithm" << YAML::Value << to_string(s.algorithm);
  e << YAML::Key << "alpha" << YAML::Value << s.alpha;
  e << YAML::Key << "beta" << YAML::Value << s.beta;
  e << YAML::Key << "cadence" << YAML::Value << s.cadence;
  e << YAML::Key << "comm_range" << YAML::Value << s.comm_range;
  e << YAML::Key << "ir_range" << YAML::Value << s.ir_range;
  e << YAML::Key << "body_radius" << YAML::Value << s.body_radius;
  e << YAML::Key << "speed" << YAML::Value << s.speed;
  e << YAML::Key << "turn_rate" << YAML::Value << s.turn_rate_deg;
  e << YAML::Key << "reverse_steps" << YAML::Value << s.reverse_steps;
  e << YAML::Key << "coherence_cadences" << YAML::Value << s.coherence_cadences;
  e << YAML::Key << "sample_interval" << YAML::Value << s.sample_interval;
  e << YAML::Key << "check_interval" << YAML::Value << s.check_interval;
  e << YAML::Key << "start_radius" << YAML::Value << s.start_radius;
  e << YAML::Key << "wake_every_step" << YAML::Value << s.wake_every_step;
  e << YAML::Key << "noise" << YAML::Value << YAML::BeginMap
    << YAML::Key << "level" << YAML::Value << s.noise.level
    << YAML::Key << "message_loss" << YAML::Value << s.noise.message_loss
    << YAML::Key << "ir" << YAML::Value << s.noise.ir
    << YAML::Key << "light" << YAML::Value << s.noise.light
    << YAML::Key << "actuator" << YAML::Value << s.noise.actuator << YAML::EndMap;
  e << YAML::Key << "clock" << YAML::Value << YAML::BeginMap
    << YAML::Key << "probability" << YAML::Value << s.clock.probability
    << YAML::Key << "max_steps" << YAML::Value << s.clock.max_steps << YAML::EndMap;
  e << YAML::Key << "initial_poses" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : s.initial_poses) {
    e << YAML::Flow << YAML::BeginSeq << p.x << p.y << p.theta_rad * 180.0 / kPi << YAML::EndSeq;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "view" << YAML::Value << YAML::BeginMap << YAML::Key << "pose_interval" << YAML::Value
    << s.view_pose_interval << YAML::EndMap;
  e << YAML::Key << "beacon" << YAML::Value << YAML::BeginMap
    << YAML::Key << "enabled" << YAML::Value << s.beacon.enabled
    << YAML::Key << "x" << YAML::Value << s.beacon.x
    << YAML::Key << "y" << YAML::Value << s.beacon.y << YAML::EndMap;
  e << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : s.obstacles) {
    e << YAML::BeginMap;
    if (o.kind == Obstacle::Kind::kDisc) {
      e << YAML::Key << "disc" << YAML::Value << YAML::Flow << YAML::BeginSeq << o.centre.x()
        << o.centre.y() << o.radius << YAML::EndSeq;
    } else {
      e << YAML::Key << "polygon" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const auto& v : o.vertices) e << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << YAML::EndSeq;
      e << YAML::EndSeq;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "faults" << YAML::Value << YAML::BeginSeq;
  for (const auto& f : s.faults) e << YAML::Load(f.yaml);
  e << YAML::EndSeq;
  e << YAML::Key << "group_betas" << YAML::Value << YAML::Flow << s.group_betas;
  e << YAML::Key << "radial_preset" << YAML::Value << to_string(s.radial_preset);
  e << YAML::Key << "radial_betas" << YAML::Value << YAML::Flow << YAML::BeginSeq << s.radial_betas[0]
    << s.radial_betas[1] << s.radial_betas[2] << YAML::EndSeq;
  if (s.radial_preset == RadialPreset::kCustom) {
    e << YAML::Key << "beta_matrix" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& row : s.beta_matrix) e << YAML::Flow << YAML::BeginSeq << row[0] << row[1] << row[2] << YAML::EndSeq;
    e << YAML::EndSeq;
  }
  e << YAML::Key << "speed_ratio" << YAML::Value << s.speed_ratio;
  const Evolution& ev = s.evolution;
  e << YAML::Key << "evolution" << YAML::Value << YAML::BeginMap
    << YAML::Key << "genome" << YAML::Value << YAML::Flow << ev.genome
    << YAML::Key << "tf_count" << YAML::Value << ev.tf_count
    << YAML::Key << "promoter_threshold" << YAML::Value << ev.promoter_threshold
    << YAML::Key << "max_genes" << YAML::Value << ev.max_genes
    << YAML::Key << "expression_rate" << YAML::Value << ev.expression_rate
    << YAML::Key << "decay" << YAML::Value << ev.decay
    << YAML::Key << "diffusion_threshold" << YAML::Value << ev.diffusion_threshold
    << YAML::Key << "diffusion_fraction" << YAML::Value << ev.diffusion_fraction
    << YAML::Key << "switch_threshold" << YAML::Value << ev.switch_threshold
    << YAML::Key << "speed_step" << YAML::Value << ev.speed_step
    << YAML::Key << "speed_min" << YAML::Value << ev.speed_min
    << YAML::Key << "speed_max" << YAML::Value << ev.speed_max
    << YAML::Key << "beta_step" << YAML::Value << ev.beta_step
    << YAML::Key << "beta_min" << YAML::Value << ev.beta_min
    << YAML::Key << "beta_max" << YAML::Value << ev.beta_max << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace swarm::scenario
