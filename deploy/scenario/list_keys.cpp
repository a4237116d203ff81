// The codecs of the list keys (keys.hpp, the rows whose codec is not
// `scalar`): each reads its key out of a scenario tree, writes it and checks
// it, the one place that knows the key's shape.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "common/numbers.hpp"
#include "scenario/agent_command.hpp"
#include "scenario/key_access.hpp"
#include "scenario/scenario.hpp"
#include "scenario/yaml_read.hpp"

namespace swarm::scenario::codecs {
namespace {

using Why = std::optional<std::string>;

int max_beta() { return static_cast<int>(key_spec("group_betas").hi); }
std::string beta_range() { return "out of range [0, " + std::to_string(max_beta()) + "]"; }
bool beta_ok(int b) { return b >= 0 && b <= max_beta(); }

void emit_ints(YAML::Emitter& e, const auto& values) {
  e << YAML::Flow << YAML::BeginSeq;
  for (int v : values) e << v;
  e << YAML::EndSeq;
}

// initial_poses: [[x, y, theta_degrees], ...]
void read_poses(const FieldReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = root["initial_poses"];
  if (!n) return;
  if (!n.IsSequence()) r.fail("initial_poses", n, "expected a list of [x, y, theta_degrees]");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto key = "initial_poses[" + std::to_string(i) + "]";
    const auto p = n[i];
    if (!p.IsSequence() || p.size() != 3) r.fail(key, p, "expected [x, y, theta_degrees]");
    InitialPose pose;
    pose.x = r.real(key, p[0], -1e9, 1e9);
    pose.y = r.real(key, p[1], -1e9, 1e9);
    pose.theta_rad = r.real(key, p[2], -1e6, 1e6) * kPi / 180.0;
    s.initial_poses.push_back(pose);
  }
  if (!s.initial_poses.empty() && static_cast<int>(s.initial_poses.size()) != s.robots) {
    r.fail("initial_poses", n,
           "has " + std::to_string(s.initial_poses.size()) + " poses for " +
               std::to_string(s.robots) + " robots");
  }
}

void emit_poses(YAML::Emitter& e, const Scenario& s) {
  e << YAML::BeginSeq;
  for (const auto& p : s.initial_poses) {
    e << YAML::Flow << YAML::BeginSeq << shortest(p.x) << shortest(p.y)
      << shortest(p.theta_rad * 180.0 / kPi) << YAML::EndSeq;
  }
  e << YAML::EndSeq;
}

Why check_poses(const Scenario& s) {
  if (!s.initial_poses.empty() && static_cast<int>(s.initial_poses.size()) != s.robots) {
    return "has " + std::to_string(s.initial_poses.size()) + " poses for " +
           std::to_string(s.robots) + " robots";
  }
  for (const auto& p : s.initial_poses) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta_rad))
      return "not finite";
  }
  return std::nullopt;
}

Obstacle read_polygon(const FieldReader& r, const std::string& key, const YAML::Node& p) {
  if (!p.IsSequence() || p.size() < 3) r.fail(key, p, "expected at least 3 [x, y] vertices");
  Obstacle ob;
  ob.kind = Obstacle::Kind::kPolygon;
  for (const auto& v : p) {
    if (!v.IsSequence() || v.size() != 2) r.fail(key, v, "expected [x, y]");
    ob.vertices.emplace_back(r.real(key, v[0], -1e9, 1e9), r.real(key, v[1], -1e9, 1e9));
  }
  // Orientation: make it counter-clockwise; reject non-convex shapes.
  double area2 = 0.0;
  for (std::size_t k = 0; k < ob.vertices.size(); ++k) {
    const auto& a = ob.vertices[k];
    const auto& b = ob.vertices[(k + 1) % ob.vertices.size()];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  if (std::abs(area2) < 1e-9) r.fail(key, p, "polygon has no area");
  if (area2 < 0) std::reverse(ob.vertices.begin(), ob.vertices.end());
  const auto m = ob.vertices.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Eigen::Vector2d e1 = ob.vertices[(k + 1) % m] - ob.vertices[k];
    const Eigen::Vector2d e2 = ob.vertices[(k + 2) % m] - ob.vertices[(k + 1) % m];
    if (e1.x() * e2.y() - e1.y() * e2.x() < -1e-12) r.fail(key, p, "polygon must be convex");
  }
  if (m > 8) r.fail(key, p, "at most 8 vertices (Box2D)");
  Eigen::Vector2d c{0, 0};
  for (const auto& v : ob.vertices) c += v;
  ob.centre = c / static_cast<double>(m);
  return ob;
}

// obstacles: [{disc: [x, y, r]}, {polygon: [[x, y], ...]}] or thesis_gaps
void read_obstacles(const FieldReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = root["obstacles"];
  if (!n) return;
  if (n.IsScalar()) {
    if (n.Scalar() != "thesis_gaps")
      r.fail("obstacles", n, "expected a list or the name thesis_gaps");
    s.obstacles = thesis_gaps();
    return;
  }
  if (!n.IsSequence()) r.fail("obstacles", n, "expected a list or the name thesis_gaps");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto key = "obstacles[" + std::to_string(i) + "]";
    const auto o = n[i];
    if (!o.IsMap()) r.fail(key, o, "expected {disc: [x, y, r]} or {polygon: [[x, y], ...]}");
    if (o["disc"] && o.size() == 1) {
      const auto d = o["disc"];
      if (!d.IsSequence() || d.size() != 3) r.fail(key + ".disc", d, "expected [x, y, radius]");
      Obstacle ob;
      ob.kind = Obstacle::Kind::kDisc;
      ob.centre = {r.real(key + ".disc", d[0], -1e9, 1e9), r.real(key + ".disc", d[1], -1e9, 1e9)};
      ob.radius = r.real(key + ".disc", d[2], 1e-6, 1e9);
      s.obstacles.push_back(ob);
    } else if (o["polygon"] && o.size() == 1) {
      s.obstacles.push_back(read_polygon(r, key + ".polygon", o["polygon"]));
    } else {
      r.fail(key, o, "expected {disc: [x, y, r]} or {polygon: [[x, y], ...]}");
    }
  }
}

void emit_obstacles(YAML::Emitter& e, const Scenario& s) {
  e << YAML::BeginSeq;
  for (const auto& o : s.obstacles) {
    e << YAML::BeginMap;
    if (o.kind == Obstacle::Kind::kDisc) {
      e << YAML::Key << "disc" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << shortest(o.centre.x()) << shortest(o.centre.y()) << shortest(o.radius) << YAML::EndSeq;
    } else {
      e << YAML::Key << "polygon" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const auto& v : o.vertices)
        e << YAML::Flow << YAML::BeginSeq << shortest(v.x()) << shortest(v.y()) << YAML::EndSeq;
      e << YAML::EndSeq;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

// faults: the fault timeline (faults.hpp)
void read_faults(const FieldReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = root["faults"];
  if (!n) return;
  if (!n.IsSequence())
    r.fail("faults", n, "expected a list of entries such as {at: 2000, kind: loss, p: 0.5}");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string key = "faults[" + std::to_string(i) + "]";
    Fault f = parse_fault(n[i], r.origin(), key, s.robots, static_cast<int>(i), false);
    if (!ids.insert(f.id).second) r.fail(key + ".id", YAML::Node(f.id), "two entries have this id");
    s.faults.push_back(std::move(f));
  }
}

void emit_faults(YAML::Emitter& e, const Scenario& s) {
  e << YAML::BeginSeq;
  for (const auto& f : s.faults) e << YAML::Load(f.yaml);
  e << YAML::EndSeq;
}

// agent_command: the robot program and its arguments (agent_command.hpp)
void read_command(const FieldReader& r, const YAML::Node& root, Scenario& s) {
  if (auto n = root["agent_command"]) s.agent_command = read_agent_command(r, n);
}

void emit_command(YAML::Emitter& e, const Scenario& s) { e << YAML::Flow << s.agent_command; }

// group_betas: 1 to 3 betas
void read_group_betas(const FieldReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = root["group_betas"];
  if (!n) return;
  if (!n.IsSequence() || n.size() < 1 || n.size() > 3) {
    r.fail("group_betas", n, "expected a list of 1 to 3 betas, e.g. [7, 3, 1] or [7, 1]");
  }
  s.group_betas.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    s.group_betas.push_back(
        static_cast<int>(r.integer("group_betas[" + std::to_string(i) + "]", n[i], 0, max_beta())));
  }
}

void emit_group_betas(YAML::Emitter& e, const Scenario& s) { e << YAML::Flow << s.group_betas; }

Why check_group_betas(const Scenario& s) {
  if (s.group_betas.empty() || s.group_betas.size() > 3) return "expected a list of 1 to 3 betas";
  if (!std::all_of(s.group_betas.begin(), s.group_betas.end(), beta_ok)) return beta_range();
  return std::nullopt;
}

// radial_betas: [own, preferred, other]
void read_radial_betas(const FieldReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node n = root["radial_betas"];
  if (!n) return;
  if (!n.IsSequence() || n.size() != 3)
    r.fail("radial_betas", n, "expected [own, preferred, other], e.g. [7, 3, 1]");
  for (std::size_t i = 0; i < 3; ++i) {
    s.radial_betas[i] =
        static_cast<int>(r.integer("radial_betas[" + std::to_string(i) + "]", n[i], 0, max_beta()));
  }
}

void emit_radial_betas(YAML::Emitter& e, const Scenario& s) { emit_ints(e, s.radial_betas); }

Why check_radial_betas(const Scenario& s) {
  if (!std::all_of(s.radial_betas.begin(), s.radial_betas.end(), beta_ok)) return beta_range();
  return std::nullopt;
}

std::string preset_conflict(const Scenario& s) {
  return std::string("conflicts with radial_preset ") + to_string(s.radial_preset) +
         " (set radial_preset: custom, or drop beta_matrix)";
}

// beta_matrix: [own group][lost robot's group]; a matrix alone means radial_preset custom,
// any other preset resolves it (after radial_betas, read before it).
void read_beta_matrix(const FieldReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node preset = root["radial_preset"];
  const YAML::Node matrix = root["beta_matrix"];
  if (!preset && matrix) s.radial_preset = RadialPreset::kCustom;
  if (matrix) {
    if (s.radial_preset != RadialPreset::kCustom) r.fail("beta_matrix", matrix, preset_conflict(s));
    if (!matrix.IsSequence() || matrix.size() != 3) {
      r.fail("beta_matrix", matrix,
             "expected 3 rows [[b00, b01, b02], [b10, b11, b12], [b20, b21, b22]]");
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const auto row = matrix[i];
      const auto key = "beta_matrix[" + std::to_string(i) + "]";
      if (!row.IsSequence() || row.size() != 3) r.fail(key, row, "expected a row of 3 betas");
      for (std::size_t j = 0; j < 3; ++j) {
        s.beta_matrix[i][j] =
            static_cast<int>(r.integer(key + "[" + std::to_string(j) + "]", row[j], 0, max_beta()));
      }
    }
  } else if (s.radial_preset == RadialPreset::kCustom) {
    r.fail("radial_preset", preset, "custom needs a beta_matrix");
  }
  if (s.radial_preset != RadialPreset::kCustom)
    s.beta_matrix = Scenario::radial_matrix(s.radial_preset, s.radial_betas);
}

void emit_beta_matrix(YAML::Emitter& e, const Scenario& s) {
  e << YAML::Flow << YAML::BeginSeq;
  for (const auto& row : s.beta_matrix) emit_ints(e, row);
  e << YAML::EndSeq;
}

Why check_beta_matrix(const Scenario& s) {
  for (const auto& row : s.beta_matrix) {
    if (!std::all_of(row.begin(), row.end(), beta_ok)) return beta_range();
  }
  if (s.radial_preset != RadialPreset::kCustom &&
      s.beta_matrix != Scenario::radial_matrix(s.radial_preset, s.radial_betas)) {
    return preset_conflict(s);
  }
  return std::nullopt;
}

// evolution.genome: integers 0..100
void read_genome(const FieldReader& r, const YAML::Node& root, Scenario& s) {
  const YAML::Node g = node_at(root, "evolution.genome");
  if (!g) return;
  if (!g.IsSequence()) r.fail("evolution.genome", g, "expected a list of integers 0..100");
  if (g.size() > 100000) r.fail("evolution.genome", g, "longer than 100000 bases");
  s.evolution.genome.clear();
  for (std::size_t i = 0; i < g.size(); ++i) {
    s.evolution.genome.push_back(
        static_cast<int>(r.integer("evolution.genome[" + std::to_string(i) + "]", g[i], 0, 100)));
  }
}

void emit_genome(YAML::Emitter& e, const Scenario& s) { e << YAML::Flow << s.evolution.genome; }

Why check_genome(const Scenario& s) {
  if (s.evolution.genome.size() > 100000) return "longer than 100000 bases";
  for (int g : s.evolution.genome) {
    if (g < 0 || g > 100) return "expected integers 0..100";
  }
  return std::nullopt;
}

Why nothing_to_check(const Scenario&) { return std::nullopt; }

}  // namespace

const ListCodec scalar{nullptr, nullptr,
                       nullptr};  // the rows of numbers, bools and choices (key_access.cpp)
const ListCodec poses{read_poses, emit_poses, check_poses};
const ListCodec obstacles{read_obstacles, emit_obstacles, nothing_to_check};
const ListCodec faults{read_faults, emit_faults, nothing_to_check};
const ListCodec command{read_command, emit_command, nothing_to_check};
const ListCodec group_betas{read_group_betas, emit_group_betas, check_group_betas};
const ListCodec radial_betas{read_radial_betas, emit_radial_betas, check_radial_betas};
const ListCodec beta_matrix{read_beta_matrix, emit_beta_matrix, check_beta_matrix};
const ListCodec genome{read_genome, emit_genome, check_genome};

}  // namespace swarm::scenario::codecs
