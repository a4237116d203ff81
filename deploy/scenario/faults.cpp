#include "scenario/faults.hpp"
#include "scenario/yaml_input.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

#include "scenario/scenario.hpp"
#include "scenario/yaml_read.hpp"
#include "scenario/yaml_text.hpp"

namespace swarm::scenario {
namespace {

const std::map<std::string, FaultKind>& kinds() {
  static const std::map<std::string, FaultKind> k = {
      {"loss", FaultKind::kLoss},       {"partition", FaultKind::kPartition}, {"heal", FaultKind::kHeal},
      {"range", FaultKind::kRange},     {"delay", FaultKind::kDelay},         {"kill", FaultKind::kKill},
      {"freeze", FaultKind::kFreeze},   {"thaw", FaultKind::kThaw},           {"restart", FaultKind::kRestart},
      {"ir", FaultKind::kIr},           {"light", FaultKind::kLight},         {"wheel", FaultKind::kWheel},
      {"clear", FaultKind::kClear}};
  return k;
}

/// Keys each kind takes, beside at, duration, kind and id.
const std::set<std::string>& kind_keys(FaultKind k) {
  static const std::map<FaultKind, std::set<std::string>> keys = {
      {FaultKind::kLoss,
       {"p", "model", "rate", "burst", "p_gb", "p_bg", "loss_good", "loss_bad", "senders", "receivers", "links",
        "directed"}},
      {FaultKind::kPartition, {"line", "region", "sets"}},
      {FaultKind::kHeal, {"target"}},
      {FaultKind::kRange, {"robot", "robots", "range", "factor", "noise", "lobes", "amplitude"}},
      {FaultKind::kDelay, {"robot", "robots", "steps", "jitter", "duplicate", "reorder"}},
      {FaultKind::kKill, {"robot", "robots"}},
      {FaultKind::kFreeze, {"robot", "robots"}},
      {FaultKind::kThaw, {"robot", "robots"}},
      {FaultKind::kRestart, {"robot", "robots"}},
      {FaultKind::kIr, {"robot", "robots", "stuck"}},
      {FaultKind::kLight, {"robot", "robots"}},
      {FaultKind::kWheel, {"robot", "robots", "side", "factor"}},
      {FaultKind::kClear, {"target"}},
  };
  return keys.at(k);
}

/// A copy of the tree, every collection in flow style, as one line.
std::string flow_text(const YAML::Node& n) {
  const YAML::Node copy = YAML::Clone(n);
  std::function<void(YAML::Node)> flow = [&](YAML::Node x) {
    if (x.IsMap() || x.IsSequence()) x.SetStyle(YAML::EmitterStyle::Flow);
    if (x.IsMap()) {
      for (auto kv : x) flow(kv.second);
    } else if (x.IsSequence()) {
      for (auto v : x) flow(v);
    }
  };
  flow(copy);
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << copy;
  return e.c_str();
}

class FaultReader : public FieldReader {
 public:
  FaultReader(std::string origin, std::string key, int robots)
      : FieldReader(std::move(origin)), key_(std::move(key)), robots_(robots) {}

  std::string k(const std::string& sub) const { return key_ + "." + sub; }

  int robot_id(const std::string& key, const YAML::Node& n) const {
    return static_cast<int>(integer(key, n, 0, robots_ - 1));
  }

  /// A robot set: an id, a list of ids, "all" or "0-9,12".
  RobotSet robot_set(const std::string& key, const YAML::Node& n) const {
    RobotSet set;
    if (n.IsSequence()) {
      set.all = false;
      for (std::size_t i = 0; i < n.size(); ++i) set.ids.push_back(robot_id(key + "[" + std::to_string(i) + "]", n[i]));
      if (set.ids.empty()) fail(key, n, "expected at least one robot id");
    } else if (n.IsScalar()) {
      try {
        (void)n.as<int64_t>();
      } catch (const YAML::Exception&) {
        return parse_robot_set(n.as<std::string>(), origin_, key, robots_);
      }
      set.all = false;
      set.ids.push_back(robot_id(key, n));
    } else {
      fail(key, n, "expected a robot id, a list of ids, 'all' or a range such as '0-9,12'");
    }
    std::sort(set.ids.begin(), set.ids.end());
    set.ids.erase(std::unique(set.ids.begin(), set.ids.end()), set.ids.end());
    return set;
  }

  std::optional<Eigen::Vector2d> point(const std::string& key, const YAML::Node& m) const {
    const bool hx = static_cast<bool>(m["x"]), hy = static_cast<bool>(m["y"]);
    if (hx != hy) fail(key, m, "give both x and y, or neither (then the swarm's centroid at the start)");
    if (!hx) return std::nullopt;
    return Eigen::Vector2d(real(key + ".x", m["x"], -1e9, 1e9), real(key + ".y", m["y"], -1e9, 1e9));
  }

  Fault read(const YAML::Node& n, int index, bool live) const {
    if (!n.IsMap()) fail(key_, n, "expected a map such as {at: 2000, duration: 1000, kind: loss, p: 1.0}");
    const auto kn = n["kind"];
    if (!kn) fail(k("kind"), YAML::Node(""), "missing; one of loss, partition, heal, range, delay, kill, freeze, thaw, "
                                           "restart, ir, light, wheel, clear");
    const auto kname = scalar<std::string>(k("kind"), kn, "a string");
    const auto it = kinds().find(kname);
    if (it == kinds().end()) {
      fail(k("kind"), kn, "unknown fault kind; one of loss, partition, heal, range, delay, kill, freeze, thaw, "
                          "restart, ir, light, wheel, clear");
    }
    Fault f;
    f.kind = it->second;
    std::set<std::string> known = kind_keys(f.kind);
    known.insert({"at", "duration", "kind", "id"});
    map_keys(key_, n, known);

    if (auto a = n["at"]) f.at = integer(k("at"), a, 0, int64_t{1} << 40);
    else if (live) f.at = -1;
    else fail(k("at"), YAML::Node(""), "missing: the step at which the fault starts");
    if (auto d = n["duration"]) {
      if (f.kind == FaultKind::kHeal || f.kind == FaultKind::kThaw || f.kind == FaultKind::kClear ||
          f.kind == FaultKind::kRestart) {
        fail(k("duration"), d, std::string("a ") + kname + " has no duration: it acts once");
      }
      f.duration = integer(k("duration"), d, 1, int64_t{1} << 40);
    }
    if (auto i = n["id"]) {
      f.id = scalar<std::string>(k("id"), i, "a name");
      if (f.id.empty() || kinds().count(f.id)) fail(k("id"), i, "must be a non-empty name other than a kind's");
    } else {
      f.id = kname + "-" + std::to_string(index);
    }
    const bool one = n["robot"] && n["robots"];
    if (one) fail(k("robot"), n["robot"], "give robot or robots, not both");
    if (auto r = n["robot"]) f.robots = robot_set(k("robot"), r);
    if (auto r = n["robots"]) f.robots = robot_set(k("robots"), r);
    const bool process = f.kind == FaultKind::kKill || f.kind == FaultKind::kFreeze || f.kind == FaultKind::kThaw ||
                         f.kind == FaultKind::kRestart;
    if (process && !n["robot"] && !n["robots"]) {
      fail(k("robots"), YAML::Node(""), std::string("missing: which robots to ") + kname);
    }

    switch (f.kind) {
      case FaultKind::kLoss: read_loss(n, f); break;
      case FaultKind::kPartition: read_partition(n, f); break;
      case FaultKind::kRange: read_range(n, f); break;
      case FaultKind::kDelay:
        if (auto v = n["steps"]) f.delay = integer(k("steps"), v, 0, 1000000);
        if (auto v = n["jitter"]) f.jitter = integer(k("jitter"), v, 0, 1000000);
        if (auto v = n["duplicate"]) f.duplicate = real(k("duplicate"), v, 0.0, 1.0);
        if (auto v = n["reorder"]) f.reorder = boolean(k("reorder"), v);
        if (f.delay == 0 && f.jitter == 0 && f.duplicate == 0.0 && !f.reorder) {
          fail(key_, n, "a delay needs steps, jitter, duplicate or reorder");
        }
        break;
      case FaultKind::kIr:
        if (auto v = n["stuck"]) {
          const auto t = v.IsScalar() ? v.Scalar() : std::string();
          if (t == "on" || t == "true") f.stuck_on = true;
          else if (t == "off" || t == "false") f.stuck_on = false;
          else fail(k("stuck"), v, "expected on or off");
        }
        break;
      case FaultKind::kWheel:
        if (auto v = n["side"]) {
          const auto t = scalar<std::string>(k("side"), v, "left or right");
          if (t == "left") f.left_wheel = true;
          else if (t == "right") f.left_wheel = false;
          else fail(k("side"), v, "expected left or right");
        }
        if (auto v = n["factor"]) f.wheel_factor = real(k("factor"), v, 0.0, 10.0);
        break;
      case FaultKind::kHeal:
      case FaultKind::kClear:
        if (auto v = n["target"]) f.target = scalar<std::string>(k("target"), v, "an id or a kind");
        if (f.kind == FaultKind::kClear && f.target.empty()) {
          fail(k("target"), n["target"], "missing: the id of the fault to clear, or a kind (e.g. loss)");
        }
        break;
      default:
        break;
    }
    f.yaml = flow_text(n);
    return f;
  }

 private:
  void read_loss(const YAML::Node& n, Fault& f) const {
    std::string model = "iid";
    if (auto m = n["model"]) model = scalar<std::string>(k("model"), m, "iid or bursty");
    if (model != "iid" && model != "bursty") fail(k("model"), n["model"], "expected iid or bursty");
    f.bursty = model == "bursty";
    if (!f.bursty) {
      for (const char* key : {"rate", "burst", "p_gb", "p_bg", "loss_good", "loss_bad"}) {
        if (n[key]) fail(k(key), n[key], "only with model: bursty");
      }
      if (!n["p"]) fail(k("p"), YAML::Node(""), "missing: the loss probability");
      f.p = real(k("p"), n["p"], 0.0, 1.0);
    } else {
      if (n["p"]) fail(k("p"), n["p"], "a bursty channel takes rate and burst, or p_gb, p_bg, loss_good, loss_bad");
      if (auto v = n["loss_good"]) f.loss_good = real(k("loss_good"), v, 0.0, 1.0);
      if (auto v = n["loss_bad"]) f.loss_bad = real(k("loss_bad"), v, 0.0, 1.0);
      const bool by_rate = n["rate"] || n["burst"];
      const bool by_prob = n["p_gb"] || n["p_bg"];
      if (by_rate == by_prob) fail(key_, n, "a bursty channel takes rate and burst, or p_gb and p_bg");
      if (by_rate) {
        // Mean loss `rate` in bursts of mean length `burst` messages (on one link):
        // p_bg = 1 / burst; the bad state's share pi = (rate - loss_good) / (loss_bad - loss_good).
        const double rate = n["rate"] ? real(k("rate"), n["rate"], 0.0, 1.0) : 0.1;
        const double burst = n["burst"] ? real(k("burst"), n["burst"], 1.0, 1e6) : 3.0;
        if (f.loss_bad <= f.loss_good || rate < f.loss_good || rate >= f.loss_bad) {
          fail(k("rate"), n["rate"] ? n["rate"] : YAML::Node(rate), "must lie in [loss_good, loss_bad)");
        }
        const double pi = (rate - f.loss_good) / (f.loss_bad - f.loss_good);
        f.p_bg = 1.0 / burst;
        f.p_gb = std::min(1.0, f.p_bg * pi / (1.0 - pi));
      } else {
        if (!n["p_gb"] || !n["p_bg"]) fail(key_, n, "give both p_gb and p_bg");
        f.p_gb = real(k("p_gb"), n["p_gb"], 0.0, 1.0);
        f.p_bg = real(k("p_bg"), n["p_bg"], 0.0, 1.0);
      }
    }
    if (auto v = n["senders"]) f.senders = robot_set(k("senders"), v);
    if (auto v = n["receivers"]) f.receivers = robot_set(k("receivers"), v);
    if (auto v = n["directed"]) f.directed = boolean(k("directed"), v);
    if (auto v = n["links"]) {
      if (!v.IsSequence() || v.size() == 0) fail(k("links"), v, "expected a list of [a, b] pairs");
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string lk = k("links") + "[" + std::to_string(i) + "]";
        if (!v[i].IsSequence() || v[i].size() != 2) fail(lk, v[i], "expected [a, b]");
        const int a = robot_id(lk + "[0]", v[i][0]), b = robot_id(lk + "[1]", v[i][1]);
        if (a == b) fail(lk, v[i], "a link joins two different robots");
        f.links.emplace_back(a, b);
      }
    } else if (n["directed"]) {
      fail(k("directed"), n["directed"], "only with links");
    }
  }

  void read_partition(const YAML::Node& n, Fault& f) const {
    const int given = (n["line"] ? 1 : 0) + (n["region"] ? 1 : 0) + (n["sets"] ? 1 : 0);
    if (given != 1) fail(key_, n, "a partition takes exactly one of line, region or sets");
    if (auto v = n["line"]) {
      f.split = Fault::Split::kLine;
      map_keys(k("line"), v, {"x", "y", "angle"});
      f.point = point(k("line"), v);
      if (auto a = v["angle"]) f.angle_deg = real(k("line.angle"), a, -360.0, 360.0);
    } else if (auto r = n["region"]) {
      f.split = Fault::Split::kRegion;
      map_keys(k("region"), r, {"x", "y", "radius"});
      f.point = point(k("region"), r);
      if (!r["radius"]) fail(k("region.radius"), YAML::Node(""), "missing");
      f.radius = real(k("region.radius"), r["radius"], 1e-6, 1e9);
    } else {
      const auto s = n["sets"];
      f.split = Fault::Split::kSets;
      if (!s.IsSequence() || s.size() == 0) fail(k("sets"), s, "expected a list of robot lists, e.g. [[0, 1], [2, 3]]");
      std::set<int> seen;
      for (std::size_t i = 0; i < s.size(); ++i) {
        const std::string sk = k("sets") + "[" + std::to_string(i) + "]";
        const RobotSet members = robot_set(sk, s[i]);
        if (members.all) fail(sk, s[i], "a set lists robots");
        for (int id : members.ids) {
          if (!seen.insert(id).second) fail(sk, s[i], "robot " + std::to_string(id) + " is in two sets");
        }
        f.sets.push_back(members.ids);
      }
    }
  }

  void read_range(const YAML::Node& n, Fault& f) const {
    if (n["range"] && n["factor"]) fail(k("factor"), n["factor"], "give range or factor, not both");
    if (auto v = n["range"]) f.range = real(k("range"), v, 0.0, 1e6);
    if (auto v = n["factor"]) f.factor = real(k("factor"), v, 0.0, 100.0);
    if (auto v = n["noise"]) f.range_noise = real(k("noise"), v, 0.0, 1.0);
    if (auto v = n["lobes"]) f.lobes = static_cast<int>(integer(k("lobes"), v, 0, 32));
    if (auto v = n["amplitude"]) f.amplitude = real(k("amplitude"), v, 0.0, 1.0);
    if ((f.lobes > 0) != (f.amplitude > 0.0)) fail(key_, n, "a direction-dependent range needs both lobes and amplitude");
    if (!f.range && !n["factor"] && f.range_noise == 0.0 && f.lobes == 0) {
      fail(key_, n, "a range fault needs range, factor, noise or lobes with amplitude");
    }
  }

  std::string key_;
  int robots_;
};

}  // namespace

const char* to_string(FaultKind k) {
  for (const auto& [name, kind] : kinds()) {
    if (kind == k) return name.c_str();
  }
  return "?";
}

bool RobotSet::contains(int robot) const { return all || std::binary_search(ids.begin(), ids.end(), robot); }

std::vector<int> parse_id_list(const std::string& text, int robots) {
  auto parse_id = [](const std::string& t, const std::string& part) {
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) {
      throw std::invalid_argument("'" + part + "' is not an id or a range A-B");
    }
    return std::stoi(t);
  };
  std::vector<int> ids;
  if (text.empty()) return ids;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = text.find(',', begin);
    const std::string part = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    const std::size_t dash = part.find('-');
    const int lo = parse_id(part.substr(0, dash), part);
    const int hi = dash == std::string::npos ? lo : parse_id(part.substr(dash + 1), part);
    if (hi < lo) throw std::invalid_argument("'" + part + "' is a reversed range");
    if (hi >= robots) {
      throw std::invalid_argument("'" + part + "' is outside the run's robots 0-" + std::to_string(robots - 1));
    }
    for (int i = lo; i <= hi; ++i) ids.push_back(i);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  std::sort(ids.begin(), ids.end());
  const auto dup = std::adjacent_find(ids.begin(), ids.end());
  if (dup != ids.end()) throw std::invalid_argument("id " + std::to_string(*dup) + " is given twice");
  return ids;
}

RobotSet parse_robot_set(const std::string& text, const std::string& origin, const std::string& key, int robots) {
  RobotSet set;
  if (text == "all") return set;
  set.all = false;
  try {
    set.ids = parse_id_list(text, robots);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(origin + ": key '" + key + "': value '" + text + "': " + e.what());
  }
  if (set.ids.empty()) {
    throw ScenarioError(origin + ": key '" + key + "': value '" + text + "': expected ids and ranges such as 0-9,12");
  }
  return set;
}

Fault parse_fault(const YAML::Node& n, const std::string& origin, const std::string& key, int robots, int index,
                  bool live) {
  return FaultReader(origin, key, robots).read(n, index, live);
}

Fault parse_fault_words(const std::vector<std::string>& words, const std::string& origin, int robots, int index) {
  if (words.empty()) {
    throw ScenarioError(origin + ": key 'kind': value '': missing; e.g. swarm fault RUN loss p=0.2 duration=1000");
  }
  YAML::Node n;
  if (words.size() == 1 && !words[0].empty() && words[0].front() == '{') {
    n = parse_yaml(words[0], origin, "fault");
  } else {
    n = YAML::Node(YAML::NodeType::Map);
    n["kind"] = words[0];
    for (std::size_t i = 1; i < words.size(); ++i) {
      const auto eq = words[i].find('=');
      if (eq == std::string::npos || eq == 0) {
        throw ScenarioError(origin + ": key '" + words[i] + "': value '': expected key=value");
      }
      const std::string key = words[i].substr(0, eq), text = words[i].substr(eq + 1);
      if (n[key]) {
        // p=0.0 p=0.5: which one was meant is not ours to guess (a file's twice-given key is refused too).
        throw ScenarioError(origin + ": key '" + key + "': value '" + text + "': given twice" +
                            (key == "kind" ? " (the first word is the kind)" : ""));
      }
      n[key] = parse_yaml(text, origin, key);
    }
  }
  return parse_fault(n, origin, "fault", robots, index, true);
}

}  // namespace swarm::scenario
