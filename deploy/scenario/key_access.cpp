#include "scenario/key_access.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <variant>

#include "common/assert.hpp"

namespace swarm::scenario {
namespace {

// A scalar key's place in a Scenario. The references are taken on a
// non-const Scenario; reading a const one goes through const_cast, never writing.
using IntRef = int& (*)(Scenario&);
using I64Ref = std::int64_t& (*)(Scenario&);
using U64Ref = std::uint64_t& (*)(Scenario&);
using RealRef = double& (*)(Scenario&);
using BoolRef = bool& (*)(Scenario&);
struct ChoiceRef {
  int (*get)(const Scenario&);
  void (*set)(Scenario&, int);
};
using Ref = std::variant<IntRef, I64Ref, U64Ref, RealRef, BoolRef, ChoiceRef>;

#define SWARM_REF(T, member) static_cast<T>([](Scenario& s) -> auto& { return s.member; })
#define SWARM_CHOICE(E, member)                                          \
  ChoiceRef{[](const Scenario& s) { return static_cast<int>(s.member); }, \
            [](Scenario& s, int v) { s.member = static_cast<E>(v); }}

const std::map<std::string_view, Ref>& bindings() {
  static const std::map<std::string_view, Ref> b = {
      {"robots", SWARM_REF(IntRef, robots)},
      {"steps", SWARM_REF(I64Ref, steps)},
      {"seed", SWARM_REF(U64Ref, seed)},
      {"mode", SWARM_CHOICE(Mode, mode)},
      {"step_ms", SWARM_REF(RealRef, step_ms)},
      {"time_scale", SWARM_REF(RealRef, time_scale)},
      {"answer_timeout", SWARM_REF(RealRef, answer_timeout)},
      {"algorithm", SWARM_CHOICE(Algorithm, algorithm)},
      {"alpha", SWARM_REF(IntRef, alpha)},
      {"beta", SWARM_REF(IntRef, beta)},
      {"cadence", SWARM_REF(IntRef, cadence)},
      {"comm_range", SWARM_REF(RealRef, comm_range)},
      {"ir_range", SWARM_REF(RealRef, ir_range)},
      {"body_radius", SWARM_REF(RealRef, body_radius)},
      {"speed", SWARM_REF(RealRef, speed)},
      {"turn_rate", SWARM_REF(RealRef, turn_rate_deg)},
      {"reverse_steps", SWARM_REF(IntRef, reverse_steps)},
      {"coherence_cadences", SWARM_REF(IntRef, coherence_cadences)},
      {"sample_interval", SWARM_REF(I64Ref, sample_interval)},
      {"check_interval", SWARM_REF(I64Ref, check_interval)},
      {"pose_interval", SWARM_REF(I64Ref, pose_interval)},
      {"start_radius", SWARM_REF(RealRef, start_radius)},
      {"wake_every_step", SWARM_REF(BoolRef, wake_every_step)},
      {"record_mcap", SWARM_REF(BoolRef, record_mcap)},
      {"view.pose_interval", SWARM_REF(I64Ref, view_pose_interval)},
      {"noise.level", SWARM_REF(RealRef, noise.level)},
      {"noise.message_loss", SWARM_REF(RealRef, noise.message_loss)},
      {"noise.ir", SWARM_REF(RealRef, noise.ir)},
      {"noise.light", SWARM_REF(RealRef, noise.light)},
      {"noise.actuator", SWARM_REF(RealRef, noise.actuator)},
      {"readings.back_turn", SWARM_CHOICE(BackTurn, readings.back_turn)},
      {"readings.spin_discards_decision", SWARM_REF(BoolRef, readings.spin_discards_decision)},
      {"readings.clock_perturbation_share", SWARM_REF(RealRef, clock.probability)},
      {"readings.clock_perturbation_steps", SWARM_REF(IntRef, clock.max_steps)},
      {"readings.actuator_noise", SWARM_CHOICE(ActuatorNoise, readings.actuator_noise)},
      {"readings.lost_after_rounds", SWARM_REF(IntRef, readings.lost_after_rounds)},
      {"readings.message_loss", SWARM_CHOICE(MessageLoss, readings.message_loss)},
      {"readings.sensor_noise", SWARM_CHOICE(SensorNoise, readings.sensor_noise)},
      {"readings.beta_count", SWARM_CHOICE(BetaCount, readings.beta_count)},
      {"readings.shared_among", SWARM_CHOICE(SharedAmong, readings.shared_among)},
      {"readings.neighbour_map", SWARM_CHOICE(NeighbourMap, readings.neighbour_map)},
      {"readings.random_turn", SWARM_CHOICE(RandomTurn, readings.random_turn)},
      {"readings.timeout_steps", SWARM_REF(IntRef, readings.timeout_steps)},
      {"readings.spin", SWARM_CHOICE(Spin, readings.spin)},
      {"beacon.enabled", SWARM_REF(BoolRef, beacon.enabled)},
      {"beacon.x", SWARM_REF(RealRef, beacon.x)},
      {"beacon.y", SWARM_REF(RealRef, beacon.y)},
      {"radial_preset", SWARM_CHOICE(RadialPreset, radial_preset)},
      {"speed_ratio", SWARM_REF(RealRef, speed_ratio)},
      {"evolution.tf_count", SWARM_REF(IntRef, evolution.tf_count)},
      {"evolution.promoter_threshold", SWARM_REF(IntRef, evolution.promoter_threshold)},
      {"evolution.max_genes", SWARM_REF(IntRef, evolution.max_genes)},
      {"evolution.expression_rate", SWARM_REF(RealRef, evolution.expression_rate)},
      {"evolution.decay", SWARM_REF(RealRef, evolution.decay)},
      {"evolution.diffusion_threshold", SWARM_REF(RealRef, evolution.diffusion_threshold)},
      {"evolution.diffusion_fraction", SWARM_REF(RealRef, evolution.diffusion_fraction)},
      {"evolution.switch_threshold", SWARM_REF(RealRef, evolution.switch_threshold)},
      {"evolution.speed_step", SWARM_REF(RealRef, evolution.speed_step)},
      {"evolution.speed_min", SWARM_REF(RealRef, evolution.speed_min)},
      {"evolution.speed_max", SWARM_REF(RealRef, evolution.speed_max)},
      {"evolution.beta_step", SWARM_REF(RealRef, evolution.beta_step)},
      {"evolution.beta_min", SWARM_REF(RealRef, evolution.beta_min)},
      {"evolution.beta_max", SWARM_REF(RealRef, evolution.beta_max)},
  };
  return b;
}

#undef SWARM_REF
#undef SWARM_CHOICE

const Ref& ref_of(const KeySpec& k) {
  const auto it = bindings().find(k.name);
  SWARM_ASSERT(it != bindings().end());
  return it->second;
}

Scenario& writable(const Scenario& s) { return const_cast<Scenario&>(s); }  // read only, see above

std::vector<std::string_view> split_choices(std::string_view choices) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  while (from <= choices.size()) {
    const auto bar = choices.find('|', from);
    const auto end = bar == std::string_view::npos ? choices.size() : bar;
    out.push_back(choices.substr(from, end - from));
    from = end + 1;
  }
  return out;
}

std::pair<std::string_view, std::string_view> split_dotted(std::string_view dotted) {
  const auto dot = dotted.find('.');
  if (dot == std::string_view::npos) return {dotted, {}};
  return {dotted.substr(0, dot), dotted.substr(dot + 1)};
}

/// The value of a number or bool key as a double (exact for the table's bounds).
double number_of(const Ref& ref, const Scenario& s) {
  Scenario& w = writable(s);
  if (auto p = std::get_if<IntRef>(&ref)) return (*p)(w);
  if (auto p = std::get_if<I64Ref>(&ref)) return static_cast<double>((*p)(w));
  if (auto p = std::get_if<U64Ref>(&ref)) return static_cast<double>((*p)(w));
  if (auto p = std::get_if<RealRef>(&ref)) return (*p)(w);
  if (auto p = std::get_if<BoolRef>(&ref)) return (*p)(w) ? 1.0 : 0.0;
  return static_cast<double>(std::get<ChoiceRef>(ref).get(s));
}

}  // namespace

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string choice_list(std::string_view choices) {
  const auto names = split_choices(choices);
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

std::string choice_name(const KeySpec& k, int index) {
  const auto names = split_choices(k.choices);
  if (index < 0 || static_cast<std::size_t>(index) >= names.size()) return "?";
  return std::string(names[static_cast<std::size_t>(index)]);
}

bool has_binding(std::string_view name) { return bindings().count(name) > 0; }

YAML::Node node_at(const YAML::Node& root, std::string_view dotted) {
  const auto [head, tail] = split_dotted(dotted);
  const YAML::Node& r = root;
  const YAML::Node top = r[std::string(head)];
  if (tail.empty() || !top || !top.IsMap()) return tail.empty() ? top : YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& t = top;
  return t[std::string(tail)];
}

void check_known_keys(const FieldReader& r, const YAML::Node& root) {
  std::set<std::string> top;
  std::map<std::string, std::set<std::string>> sub;
  for (const KeySpec& k : keys()) {
    for (std::string_view name : {k.name, k.alias}) {
      if (name.empty()) continue;
      const auto [head, tail] = split_dotted(name);
      top.insert(std::string(head));
      if (!tail.empty()) sub[std::string(head)].insert(std::string(tail));
    }
  }
  r.map_keys("", root, top);
  for (const auto& [head, known] : sub) {
    if (auto n = root[head]) r.map_keys(head, n, known);
  }
}

void read_scalar_keys(const FieldReader& r, const YAML::Node& root, Scenario& s) {
  for (const KeySpec& k : keys()) {
    if (k.type == KeyType::kList) continue;
    std::string name(k.name);
    YAML::Node n = node_at(root, k.name);
    if (!k.alias.empty()) {
      const YAML::Node old = node_at(root, k.alias);
      if (n && old) r.fail(std::string(k.alias), old, "an older name of " + name + ", which is set too");
      if (old) {
        n = old;
        name = std::string(k.alias);
      }
    }
    const Ref& ref = ref_of(k);
    if (!n) {
      if (!k.follows.empty()) {
        const KeySpec* followed = find_key(k.follows);
        SWARM_ASSERT(followed != nullptr);
        const Ref& from = ref_of(*followed);
        if (auto pl = std::get_if<I64Ref>(&ref)) (*pl)(s) = std::get<I64Ref>(from)(s);
        else std::get<RealRef>(ref)(s) = std::get<RealRef>(from)(s);
      }
      continue;
    }
    switch (k.type) {
      case KeyType::kInt: {
        const auto v = r.integer(name, n, static_cast<std::int64_t>(k.lo), static_cast<std::int64_t>(k.hi));
        if (auto pi = std::get_if<IntRef>(&ref)) (*pi)(s) = static_cast<int>(v);
        else if (auto pl = std::get_if<I64Ref>(&ref)) (*pl)(s) = v;
        else std::get<U64Ref>(ref)(s) = static_cast<std::uint64_t>(v);
        break;
      }
      case KeyType::kReal: std::get<RealRef>(ref)(s) = r.real(name, n, k.lo, k.hi); break;
      case KeyType::kBool: std::get<BoolRef>(ref)(s) = r.boolean(name, n); break;
      case KeyType::kChoice: {
        const auto v = r.scalar<std::string>(name, n, "a string");
        const auto names = split_choices(k.choices);
        std::size_t i = 0;
        while (i < names.size() && names[i] != v) ++i;
        if (i == names.size()) r.fail(name, n, "expected " + choice_list(k.choices));
        std::get<ChoiceRef>(ref).set(s, static_cast<int>(i));
        break;
      }
      case KeyType::kList: break;
    }
  }
}

void emit_scalar(YAML::Emitter& e, const KeySpec& k, const Scenario& s) {
  const Ref& ref = ref_of(k);
  Scenario& w = writable(s);
  if (auto pi = std::get_if<IntRef>(&ref)) e << (*pi)(w);
  else if (auto pl = std::get_if<I64Ref>(&ref)) e << (*pl)(w);
  else if (auto pu = std::get_if<U64Ref>(&ref)) e << (*pu)(w);
  else if (auto pr = std::get_if<RealRef>(&ref)) e << shortest((*pr)(w));
  else if (auto pb = std::get_if<BoolRef>(&ref)) e << (*pb)(w);
  else e << choice_name(k, std::get<ChoiceRef>(ref).get(s));
}

std::optional<std::string> scalar_text(const KeySpec& k, const Scenario& s) {
  if (k.type == KeyType::kList) return std::nullopt;
  const Ref& ref = ref_of(k);
  if (k.type == KeyType::kChoice) return choice_name(k, std::get<ChoiceRef>(ref).get(s));
  if (k.type == KeyType::kBool) return number_of(ref, s) != 0.0 ? "true" : "false";
  if (auto p = std::get_if<I64Ref>(&ref)) return std::to_string((*p)(writable(s)));
  if (auto p = std::get_if<U64Ref>(&ref)) return std::to_string((*p)(writable(s)));
  if (auto p = std::get_if<IntRef>(&ref)) return std::to_string((*p)(writable(s)));
  return shortest(number_of(ref, s));
}

std::optional<std::string> scalar_problem(const KeySpec& k, const Scenario& s) {
  const Ref& ref = ref_of(k);
  const double v = number_of(ref, s);
  switch (k.type) {
    case KeyType::kInt:
      if (v < k.lo || v > k.hi) {
        return "out of range [" + std::to_string(static_cast<std::int64_t>(k.lo)) + ", " +
               std::to_string(static_cast<std::int64_t>(k.hi)) + "]";
      }
      return std::nullopt;
    case KeyType::kReal:
      if (!std::isfinite(v) || v < k.lo || v > k.hi) {
        std::ostringstream os;
        os << "out of range [" << k.lo << ", " << k.hi << "]";
        return os.str();
      }
      return std::nullopt;
    case KeyType::kChoice:
      if (choice_name(k, static_cast<int>(v)) == "?") return "expected " + choice_list(k.choices);
      return std::nullopt;
    case KeyType::kBool:
    case KeyType::kList: return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace swarm::scenario
