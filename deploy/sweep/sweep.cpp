#include "sweep/sweep.hpp"

// GCC 12 warns falsely on `"," + std::string` once inlined (GCC bug 105651).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/csv.hpp"
#include "common/suggest.hpp"
#include "monitor/core/metrics.hpp"
#include "scenario/yaml_input.hpp"
#include "scenario/yaml_read.hpp"
#include "scenario/yaml_text.hpp"

namespace swarm::sweep {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kMaxSteps = int64_t{1} << 40;
constexpr uint64_t kMaxSeed = uint64_t{1} << 62;
constexpr std::size_t kMaxRuns = 1000000;
constexpr int64_t kQuickSteps = 5000;
/// A varied key that only names cells (never given to swarm run).
const std::string kLabel = "label";

std::string value_text(const YAML::Node& n) {
  std::string out = scenario::describe(n);
  if (out.size() > 80) out = out.substr(0, 77) + "...";
  return out;
}

/// The checked reader of scenario files, with values cut short in error lines, and the sweep's seeds.
class Reader : public scenario::FieldReader {
 public:
  explicit Reader(std::string origin) : FieldReader(std::move(origin), 80) {}
  /// A list of seeds, "a-b", or {from: a, to: b}.
  std::vector<uint64_t> seeds(const std::string& key, const YAML::Node& n) const {
    std::vector<uint64_t> out;
    const auto seed = [&](const std::string& k, const YAML::Node& v) {
      return static_cast<uint64_t>(integer(k, v, 0, static_cast<int64_t>(kMaxSeed)));
    };
    const auto range = [&](uint64_t a, uint64_t b) {
      if (b < a) fail(key, n, "an empty range (to below from)");
      if (b - a >= kMaxRuns) fail(key, n, "more than 1,000,000 seeds");
      for (uint64_t s = a; s <= b; ++s) out.push_back(s);
    };
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) out.push_back(seed(key + "[" + std::to_string(i) + "]", n[i]));
    } else if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string k = kv.first.Scalar();
        if (k != "from" && k != "to") fail(key + "." + k, kv.second, "unknown key (expected from and to)");
      }
      if (!n["from"] || !n["to"]) fail(key, n, "expected {from: A, to: B}");
      range(seed(key + ".from", n["from"]), seed(key + ".to", n["to"]));
    } else if (n.IsScalar()) {
      const std::string t = n.Scalar();
      const auto dash = t.find('-');
      if (dash == std::string::npos || dash == 0) {
        out.push_back(seed(key, n));
      } else {
        uint64_t a = 0, b = 0;
        const auto* first = t.data();
        const auto* mid = t.data() + dash;
        const auto* last = t.data() + t.size();
        const auto ra = std::from_chars(first, mid, a);
        const auto rb = std::from_chars(mid + 1, last, b);
        if (ra.ec != std::errc() || ra.ptr != mid || rb.ec != std::errc() || rb.ptr != last || a > kMaxSeed ||
            b > kMaxSeed) {
          fail(key, n, "expected seeds as a list, A-B or {from: A, to: B}");
        }
        range(a, b);
      }
    } else {
      fail(key, n, "expected seeds as a list, A-B or {from: A, to: B}");
    }
    if (out.empty()) fail(key, n, "no seeds");
    std::set<uint64_t> seen;
    for (auto s : out) {
      if (!seen.insert(s).second) fail(key, std::to_string(s), "a seed given twice");
    }
    return out;
  }
};

/// Keys the sweep sets on every run itself.
bool own_key(const std::string& k) { return k == "seed" || k == "steps" || k == "mode"; }

void check_scenario_key(const Reader& r, const std::string& where, const std::string& key, const YAML::Node& n) {
  if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos) {
    r.fail(where, n, "not a scenario key");
  }
  if (own_key(key)) r.fail(where, n, "set by the sweep itself (use its own key: seeds, steps, mode)");
}

/// Nested maps become dotted keys; anything else is one value.
void flatten(const Reader& r, const std::string& prefix, const YAML::Node& n, std::vector<std::string>& out) {
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) r.fail(prefix.empty() ? "set" : "set." + prefix, kv.first, "expected a key");
    const std::string key = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    if (kv.second.IsMap() && kv.second.size() > 0) {
      flatten(r, key, kv.second, out);
    } else {
      check_scenario_key(r, "set." + key, key, kv.second);
      out.push_back(key + "=" + scenario::describe(kv.second));
    }
  }
}

/// One key's list of values (vary or zip).
std::vector<std::string> value_list(const Reader& r, const std::string& where, const YAML::Node& n, bool unique = true) {
  if (!n.IsSequence() || n.size() == 0) r.fail(where, n, "expected a non-empty list of values");
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string t = scenario::describe(n[i]);
    if (n[i].IsNull()) r.fail(where + "[" + std::to_string(i) + "]", n[i], "an empty value");
    if (!seen.insert(t).second && unique) r.fail(where, t, "a value given twice");
    out.push_back(t);
  }
  return out;
}

Axis zip_axis(const Reader& r, const std::string& where, const YAML::Node& n) {
  if (!n.IsMap() || n.size() == 0) r.fail(where, n, "expected a map of keys to lists of equal length");
  Axis a;
  a.zip = true;
  std::vector<std::vector<std::string>> columns;
  for (const auto& kv : n) {
    const std::string key = kv.first.Scalar();
    check_scenario_key(r, where + "." + key, key, kv.second);
    auto vals = value_list(r, where + "." + key, kv.second, false);
    if (!columns.empty() && vals.size() != columns.front().size()) {
      r.fail(where + "." + key, kv.second,
             "has " + std::to_string(vals.size()) + " values, the others " + std::to_string(columns.front().size()));
    }
    a.keys.push_back(key);
    columns.push_back(std::move(vals));
  }
  std::set<std::vector<std::string>> seen;
  for (std::size_t i = 0; i < columns.front().size(); ++i) {
    std::vector<std::string> v;
    for (const auto& c : columns) v.push_back(c[i]);
    if (!seen.insert(v).second) r.fail(where, "position " + std::to_string(i), "the same values as an earlier position");
    a.values.push_back(std::move(v));
  }
  return a;
}

/// A folder-name-safe form of a value.
std::string safe(const std::string& v) {
  std::string out;
  for (char ch : v) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '.' ||
                    ch == '_';
    if (ok) {
      out += ch;
    } else if (ch == '-') {
      out += 'm';  // a minus: "-10" and "10" must differ
    } else if (ch == ',' && (out.empty() || out.back() != '-')) {
      out += '-';
    }
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  if (out.size() > 40) out.resize(40);
  return out.empty() ? "x" : out;
}

std::string pad(int i, int width) {
  std::string s = std::to_string(i);
  if (static_cast<int>(s.size()) < width) s.insert(0, static_cast<std::size_t>(width) - s.size(), '0');
  return s;
}

}  // namespace

// ---------------------------------------------------------------- windows

namespace {

struct WindowName {
  const char* name;
  Window::Kind kind;
  bool takes_k;
};
constexpr WindowName kWindowNames[] = {
    {"whole", Window::Kind::kWhole, false},          {"last", Window::Kind::kLast, true},
    {"second_half", Window::Kind::kSecondHalf, false}, {"final", Window::Kind::kFinal, false},
    {"minus_first", Window::Kind::kMinusFirst, true},  {"over_first", Window::Kind::kOverFirst, true},
};
constexpr int kMaxWindowSamples = 1000000;
constexpr std::array<const char*, 4> kOdometry = {"forward", "turn", "reverse", "stop"};

const WindowName& window_name(Window::Kind kind) {
  for (const auto& n : kWindowNames) {
    if (n.kind == kind) return n;
  }
  throw std::logic_error("window kind without a name");
}

}  // namespace

Window parse_window(const std::string& text) {
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  for (const auto& n : kWindowNames) {
    if (name != n.name) continue;
    Window w{n.kind, 0};
    if (!n.takes_k) {
      if (colon != std::string::npos) throw std::invalid_argument(std::string(n.name) + " takes no sample count");
      return w;
    }
    const std::string k = colon == std::string::npos ? "" : text.substr(colon + 1);
    const auto res = std::from_chars(k.data(), k.data() + k.size(), w.k);
    if (k.empty() || res.ec != std::errc() || res.ptr != k.data() + k.size() || w.k < 1 || w.k > kMaxWindowSamples) {
      throw std::invalid_argument(std::string("expected ") + n.name + ":K with K a sample count from 1 to 1000000");
    }
    return w;
  }
  throw std::invalid_argument("unknown window (expected whole, last:K, second_half, final, minus_first:K or over_first:K)");
}

std::string Windowed::window_text() const {
  const auto& n = window_name(window.kind);
  return n.takes_k ? std::string(n.name) + ":" + std::to_string(window.k) : std::string(n.name);
}

std::string Windowed::column() const {
  const auto& n = window_name(window.kind);
  return measure + "_" + n.name + (n.takes_k ? std::to_string(window.k) : std::string());
}

std::map<std::string, double> windowed_values(const std::vector<Windowed>& ws, const std::string& metrics_csv) {
  std::istringstream in(metrics_csv);
  std::string line;
  const auto split = [](const std::string& l) { return csv::split_row(l); };
  if (!std::getline(in, line)) return {};
  const auto header = split(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  if (!col.count("step")) throw std::runtime_error("metrics.csv: no step column");
  std::vector<double> steps;
  std::map<std::string, std::vector<double>> series;  // measure -> values (NaN where empty)
  for (const auto& w : ws) {
    if (col.count(w.measure)) series[w.measure];
  }
  const bool has_odometry =
      std::all_of(kOdometry.begin(), kOdometry.end(), [&](const char* c) { return col.count(c) > 0; });
  const std::set<std::string> shares(kOdometry.begin(), kOdometry.end());
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != header.size()) {
      throw std::runtime_error("metrics.csv: row " + std::to_string(row) + " has " + std::to_string(cells.size()) +
                               " fields, the header " + std::to_string(header.size()));
    }
    const auto value = [&](const std::string& c) {
      const std::string& t = cells[col.at(c)];
      if (t.empty()) return std::nan("");
      double v = 0.0;
      const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
      if (res.ec != std::errc() || res.ptr != t.data() + t.size()) {
        throw std::runtime_error("metrics.csv: row " + std::to_string(row) + ", column " + c + ": '" + t + "' is not a number");
      }
      return v;
    };
    steps.push_back(value("step"));
    // The odometry shares of a sample with no wheel time since the last one
    // (step 0) are written as 0 but are no sample: the monitor's run means skip them too.
    bool odometry = true;
    if (has_odometry) {
      double total = 0.0;
      for (const char* c : kOdometry) {
        const double x = value(c);
        total += std::isnan(x) ? 0.0 : x;
      }
      odometry = total > 0.0;
    }
    for (auto& [m, v] : series) v.push_back(!odometry && shares.count(m) ? std::nan("") : value(m));
  }
  std::map<std::string, double> out;
  if (steps.empty()) return out;
  const auto mean = [](const std::vector<double>& v, std::size_t from, std::size_t to) -> std::optional<double> {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = from; i < to; ++i) {
      if (std::isnan(v[i])) continue;
      sum += v[i];
      ++n;
    }
    if (n == 0) return std::nullopt;
    return sum / n;
  };
  const std::size_t n = steps.size();
  for (const auto& w : ws) {
    const auto it = series.find(w.measure);
    if (it == series.end()) continue;
    const auto& v = it->second;
    const auto k = static_cast<std::size_t>(w.window.k);
    std::optional<double> x;
    switch (w.window.kind) {
      case Window::Kind::kWhole: x = mean(v, 0, n); break;
      case Window::Kind::kLast:
        if (k <= n) x = mean(v, n - k, n);
        break;
      case Window::Kind::kSecondHalf: {
        const double half = steps.back() / 2.0;
        std::size_t from = 0;
        while (from < n && steps[from] < half) ++from;
        x = mean(v, from, n);
        break;
      }
      case Window::Kind::kFinal:
        if (!std::isnan(v.back())) x = v.back();
        break;
      case Window::Kind::kMinusFirst:
      case Window::Kind::kOverFirst: {
        if (k >= n || std::isnan(v.back())) break;  // the baseline and at least one sample after it
        const auto base = mean(v, 0, k);
        if (!base) break;
        if (w.window.kind == Window::Kind::kMinusFirst) x = v.back() - *base;
        else if (*base != 0.0) x = v.back() / *base;
        break;
      }
    }
    if (x && std::isfinite(*x)) out[w.column()] = *x;
  }
  return out;
}

// ---------------------------------------------------------------- the sweep file

namespace {

/// Every column a run's metrics.csv may have (the widest set of optional
/// measures: a beacon, three groups, localisation), its step aside: what a
/// measure or a window may name.
const std::set<std::string>& metric_names() {
  static const std::set<std::string> names = [] {
    std::set<std::string> out;
    monitor::MeasureSet widest;
    widest.taxis = true;
    widest.groups = monitor::kGroupCount;
    widest.localisation = true;
    for (const auto& c : monitor::metrics_columns(widest)) {
      if (c.name != "step") out.insert(c.name);
    }
    return out;
  }();
  return names;
}

/// `base`: the scenario file, beside the sweep file or in the working folder.
void read_base(Reader& r, const YAML::Node& n, Sweep& s, const std::string& file_dir) {
  const std::string base = r.text("base", n);
  fs::path b(base);
  if (b.is_relative()) {
    const fs::path beside = fs::path(file_dir.empty() ? "." : file_dir) / b;
    if (fs::exists(beside)) b = beside;
  }
  if (!fs::is_regular_file(b)) r.fail("base", base, "no such scenario file (beside the sweep file or in the working folder)");
  s.base = fs::absolute(b).lexically_normal().string();
}

/// `set`: a map of scenario keys, or a list of key=value.
void read_set(Reader& r, const YAML::Node& n, Sweep& s) {
  if (n.IsMap()) {
    flatten(r, "", n, s.set);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string k = "set[" + std::to_string(i) + "]";
      const std::string a = r.text(k, n[i]);
      const auto eq = a.find('=');
      if (eq == std::string::npos || eq == 0) r.fail(k, n[i], "expected key=value");
      check_scenario_key(r, k, a.substr(0, eq), n[i]);
      s.set.push_back(a);
    }
  } else if (!n.IsNull()) {
    r.fail("set", n, "expected a map of scenario keys or a list of key=value");
  }
}

/// `vary`: one axis per key, each with its list of values.
void read_vary(Reader& r, const YAML::Node& n, Sweep& s) {
  if (!n.IsMap()) r.fail("vary", n, "expected a map of keys to lists of values");
  for (const auto& kv : n) {
    const std::string key = kv.first.Scalar();
    check_scenario_key(r, "vary." + key, key, kv.second);
    Axis a;
    a.keys = {key};
    for (auto& v : value_list(r, "vary." + key, kv.second)) a.values.push_back({v});
    s.axes.push_back(std::move(a));
  }
}

/// `measures`: columns of metrics.csv (or wall_s) for the tables.
void read_measures(Reader& r, const YAML::Node& n, Sweep& s) {
  if (!n.IsSequence()) r.fail("measures", n, "expected a list of metric names");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string key = "measures[" + std::to_string(i) + "]";
    const std::string m = r.text(key, n[i]);
    if (m != "wall_s" && !metric_names().count(m)) {
      r.fail(key, n[i], "not a measure of a run (a column of metrics.csv, or wall_s)" + suggest::did_you_mean(m, metric_names()));
    }
    s.measures.push_back(m);
  }
}

/// `windows`: per measure, one window or a list of them.
void read_windows(Reader& r, const YAML::Node& n, Sweep& s) {
  if (!n.IsMap()) r.fail("windows", n, "expected a map of measures to a window or a list of windows");
  std::set<std::string> seen;
  for (const auto& kv : n) {
    const std::string m = kv.first.Scalar();
    const std::string where = "windows." + m;
    if (!metric_names().count(m)) {
      r.fail(where, kv.second, "not a column of metrics.csv" + suggest::did_you_mean(m, metric_names()));
    }
    std::vector<std::string> texts;
    if (kv.second.IsSequence()) {
      for (std::size_t i = 0; i < kv.second.size(); ++i) texts.push_back(r.text(where + "[" + std::to_string(i) + "]", kv.second[i]));
    } else {
      texts.push_back(r.text(where, kv.second));
    }
    if (texts.empty()) r.fail(where, kv.second, "expected a window or a list of windows");
    for (const auto& t : texts) {
      Windowed w{m, {}};
      try {
        w.window = parse_window(t);
      } catch (const std::invalid_argument& e) {
        r.fail(where, t, e.what());
      }
      if (!seen.insert(w.column()).second) r.fail(where, t, "a window given twice");
      s.windows.push_back(w);
    }
  }
}

/// `quick`: the seeds and steps of --quick.
void read_quick(Reader& r, const YAML::Node& n, Sweep& s) {
  if (!n.IsMap()) r.fail("quick", n, "expected {seeds: ..., steps: ...}");
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    if (k != "seeds" && k != "steps") r.fail("quick." + k, kv.second, "unknown key (expected seeds and steps)");
  }
  if (auto q = n["seeds"]) s.quick_seeds = r.seeds("quick.seeds", q);
  if (auto q = n["steps"]) s.quick_steps = r.integer("quick.steps", q, 1, kMaxSteps);
}

/// `slurm`: sbatch options, chunk and parallel.
void read_slurm(Reader& r, const YAML::Node& n, Sweep& s) {
  if (!n.IsMap()) r.fail("slurm", n, "expected {options: [...], chunk: N, parallel: P}");
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    if (k != "options" && k != "chunk" && k != "parallel") {
      r.fail("slurm." + k, kv.second, "unknown key (expected options, chunk and parallel)");
    }
  }
  if (auto o = n["options"]) {
    if (!o.IsSequence()) r.fail("slurm.options", o, "expected a list of sbatch options, e.g. [--partition=main, --time=2:00:00]");
    for (std::size_t i = 0; i < o.size(); ++i) {
      const std::string k = "slurm.options[" + std::to_string(i) + "]";
      const std::string t = r.text(k, o[i]);
      if (t.rfind("-", 0) != 0) r.fail(k, t, "expected an sbatch option (starting with -)");
      s.slurm_options.push_back(t);
    }
  }
  if (auto c = n["chunk"]) s.slurm_chunk = static_cast<int>(r.integer("slurm.chunk", c, 1, 100000));
  if (auto c = n["parallel"]) s.slurm_parallel = static_cast<int>(r.integer("slurm.parallel", c, 1, 100000));
}

/// No key varied twice, nor both set and varied.
void check_axes(Reader& r, const Sweep& s) {
  std::set<std::string> seen;
  for (const auto& a : s.axes) {
    for (const auto& k : a.keys) {
      if (!seen.insert(k).second) r.fail(k, k, "varied twice (in vary and zip, or in two zips)");
    }
  }
  for (const auto& kv : s.set) {
    const std::string k = kv.substr(0, kv.find('='));
    if (seen.count(k)) r.fail("set." + k, kv.substr(kv.find('=') + 1), "also varied (vary or zip)");
  }
}

}  // namespace

Sweep parse(const std::string& yaml_text, const std::string& origin, const std::string& file_dir) {
  Reader r(origin);
  YAML::Node root = scenario::parse_yaml(yaml_text, origin);
  if (root.IsNull()) r.fail("", root, "an empty sweep file (expected base, vary, seeds, ...)");
  if (!root.IsMap()) r.fail("", root, "expected a map of keys");
  static const std::set<std::string> known = {"title", "base", "set",      "vary",    "zip",  "seeds",
                                              "steps", "mode", "measures", "windows", "quick", "slurm"};
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : value_text(kv.first);
    if (!known.count(key)) r.fail(key, kv.second, "unknown key");
  }
  Sweep s;
  s.file = origin;
  if (auto n = root["title"]) s.title = r.text("title", n);
  if (auto n = root["base"]) read_base(r, n, s, file_dir);
  if (auto n = root["set"]) read_set(r, n, s);
  if (auto n = root["vary"]) read_vary(r, n, s);
  if (auto n = root["zip"]) {
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) s.axes.push_back(zip_axis(r, "zip[" + std::to_string(i) + "]", n[i]));
    } else {
      s.axes.push_back(zip_axis(r, "zip", n));
    }
  }
  check_axes(r, s);
  if (auto n = root["seeds"]) {
    s.seeds = r.seeds("seeds", n);
  } else {
    r.fail("seeds", "", "missing (a list, A-B or {from: A, to: B})");
  }
  if (auto n = root["steps"]) s.steps = r.integer("steps", n, 1, kMaxSteps);
  if (auto n = root["mode"]) {
    s.mode = r.text("mode", n);
    if (s.mode != "lockstep" && s.mode != "realtime") r.fail("mode", n, "expected lockstep or realtime");
  }
  if (auto n = root["measures"]) read_measures(r, n, s);
  if (auto n = root["windows"]) read_windows(r, n, s);
  if (auto n = root["quick"]) read_quick(r, n, s);
  if (auto n = root["slurm"]) read_slurm(r, n, s);
  std::size_t total = s.seeds.size();
  for (const auto& a : s.axes) {
    total *= a.values.size();
    if (total > kMaxRuns) r.fail("vary", std::to_string(total) + "+", "more than 1,000,000 runs");
  }
  return s;
}

Sweep load(const std::string& path) {
  return parse(scenario::read_input_file(path, "sweep"), path, fs::path(path).parent_path().string());
}

void apply_quick(Sweep& s) {
  if (s.quick) return;
  s.quick = true;
  if (!s.quick_seeds.empty()) {
    s.seeds = s.quick_seeds;
  } else if (s.seeds.size() > 2) {
    s.seeds.resize(2);
  }
  if (s.quick_steps) {
    s.steps = s.quick_steps;
  } else {
    s.steps = std::min(s.steps.value_or(kQuickSteps), kQuickSteps);
  }
}

void add_sets(Sweep& s, const std::vector<std::string>& sets) {
  Reader r("--set");
  const auto varied = varied_keys(s);
  for (const auto& a : sets) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) r.fail(a, "", "expected key=value");
    const std::string key = a.substr(0, eq), value = a.substr(eq + 1);
    if (own_key(key)) r.fail(key, value, "set by the sweep itself (the sweep file's seeds, steps, mode)");
    if (std::find(varied.begin(), varied.end(), key) != varied.end()) r.fail(key, value, "varied by the sweep " + s.file);
    s.set.push_back(a);
  }
}

// ---------------------------------------------------------------- the grid

std::vector<std::string> varied_keys(const Sweep& s) {
  std::vector<std::string> out;
  for (const auto& a : s.axes) out.insert(out.end(), a.keys.begin(), a.keys.end());
  return out;
}

std::vector<Cell> cells(const Sweep& s) {
  std::size_t n = 1;
  for (const auto& a : s.axes) n *= a.values.size();
  const int width = static_cast<int>(std::to_string(n > 0 ? n - 1 : 0).size());
  std::vector<Cell> out;
  for (std::size_t i = 0; i < n; ++i) {
    Cell c;
    c.index = static_cast<int>(i);
    // Mixed radix, the last axis fastest.
    std::vector<std::size_t> pos(s.axes.size());
    std::size_t rest = i;
    for (std::size_t k = s.axes.size(); k-- > 0;) {
      pos[k] = rest % s.axes[k].values.size();
      rest /= s.axes[k].values.size();
    }
    c.name = pad(c.index, std::max(width, 3));
    for (std::size_t k = 0; k < s.axes.size(); ++k) {
      const auto& a = s.axes[k];
      for (std::size_t j = 0; j < a.keys.size(); ++j) {
        c.params.emplace_back(a.keys[j], a.values[pos[k]][j]);
        const bool labelled = std::find(a.keys.begin(), a.keys.end(), kLabel) != a.keys.end();
        if (labelled ? a.keys[j] == kLabel : j == 0) c.name += "_" + safe(a.keys[j]) + "-" + safe(a.values[pos[k]][j]);
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<std::string> overrides(const Sweep& s, const Cell& c, uint64_t seed) {
  std::vector<std::string> out = s.set;
  for (const auto& [k, v] : c.params) {
    if (k != kLabel) out.push_back(k + "=" + v);
  }
  if (s.steps) out.push_back("steps=" + std::to_string(*s.steps));
  out.push_back("seed=" + std::to_string(seed));
  out.push_back("mode=" + s.mode);
  return out;
}

std::string run_rel_dir(const Cell& c, uint64_t seed) { return "runs/" + c.name + "/" + std::to_string(seed); }

std::string plan_json(const Sweep& s, const std::map<std::string, std::string>& fixed) {
  nlohmann::json j;
  j["file"] = s.file;
  j["title"] = s.title;
  j["base"] = s.base ? nlohmann::json(*s.base) : nlohmann::json(nullptr);
  j["set"] = s.set;
  j["axes"] = nlohmann::json::array();
  for (const auto& a : s.axes) j["axes"].push_back({{"keys", a.keys}, {"values", a.values}, {"zip", a.zip}});
  j["seeds"] = s.seeds;
  j["steps"] = s.steps ? nlohmann::json(*s.steps) : nlohmann::json(nullptr);
  j["mode"] = s.mode;
  j["quick"] = s.quick;
  j["measures"] = s.measures;
  j["windows"] = nlohmann::json::array();
  for (const auto& w : s.windows) j["windows"].push_back({{"measure", w.measure}, {"window", w.window_text()}, {"column", w.column()}});
  j["cells"] = nlohmann::json::array();
  for (const auto& c : cells(s)) {
    nlohmann::json p = nlohmann::json::object();
    for (const auto& [k, v] : c.params) p[k] = v;
    j["cells"].push_back({{"index", c.index}, {"name", c.name}, {"params", p}});
  }
  j["fixed"] = fixed;
  return j.dump(2) + "\n";
}

std::string plan_mismatch(const std::string& stored_json, const std::string& now_json) {
  nlohmann::json a, b;
  try {
    a = nlohmann::json::parse(stored_json);
  } catch (const nlohmann::json::exception&) {
    return "sweep.json (unreadable)";
  }
  b = nlohmann::json::parse(now_json);
  // What the runs depend on; title, measures and the file's name may change.
  for (const char* k : {"base", "set", "axes", "seeds", "steps", "mode"}) {
    if (a.value(k, nlohmann::json()) != b.value(k, nlohmann::json())) return k;
  }
  return "";
}

// ---------------------------------------------------------------- run folders

bool finished(const std::string& summary_json, uint64_t seed, std::optional<int64_t> steps) {
  try {
    const auto j = nlohmann::json::parse(summary_json);
    if (j.value("status", "") != "completed") return false;
    if (j.value("seed", uint64_t{0}) != seed) return false;
    if (steps && j.value("steps", int64_t{-1}) != *steps) return false;
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

RunResult result_from_summary(const std::string& summary_json, int cell, uint64_t seed, const std::string& run_dir) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(summary_json);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("summary.json: ") + e.what());
  }
  RunResult r;
  r.cell = cell;
  r.seed = seed;
  r.run_dir = run_dir;
  r.status = j.value("status", "failed");
  r.successful = j.value("successful", false);
  r.coherent = j.value("coherent", false);
  if (j.contains("disconnected_at") && j["disconnected_at"].is_number()) r.disconnected_at = j["disconnected_at"].get<int64_t>();
  if (j.contains("means") && j["means"].is_object()) {
    for (const auto& [k, v] : j["means"].items()) {
      if (k != "rows" && v.is_number()) r.means[k] = v.get<double>();
    }
  }
  r.wall_s = j.value("wall_s", 0.0);
  r.engine = j.value("engine", std::string("processes"));
  return r;
}

void add_windows(const Sweep& s, const std::string& metrics_csv, RunResult& r) {
  if (s.windows.empty()) return;
  for (const auto& [k, v] : windowed_values(s.windows, metrics_csv)) r.means[k] = v;
}

RunResult failed_result(int cell, uint64_t seed, const std::string& run_dir, const std::string& status) {
  RunResult r;
  r.cell = cell;
  r.seed = seed;
  r.run_dir = run_dir;
  r.status = status;
  return r;
}

// ---------------------------------------------------------------- statistics and tables

Moments moments(const std::vector<double>& v) {
  Moments m;
  m.n = static_cast<int>(v.size());
  if (v.empty()) return m;
  double sum = 0.0;
  for (double x : v) sum += x;
  m.mean = sum / static_cast<double>(v.size());
  if (v.size() >= 2) {
    double ss = 0.0;
    for (double x : v) ss += (x - m.mean) * (x - m.mean);
    m.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return m;
}

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string csv_field(const std::string& v) { return csv::field(v); }

std::vector<std::string> measure_names(const std::vector<RunResult>& rs) {
  std::set<std::string> names;
  for (const auto& r : rs) {
    for (const auto& [k, v] : r.means) names.insert(k);
  }
  std::vector<std::string> out(names.begin(), names.end());
  out.push_back("wall_s");
  return out;
}

namespace {

std::optional<double> measure(const RunResult& r, const std::string& name) {
  if (name == "wall_s") return r.wall_s;
  const auto it = r.means.find(name);
  if (it == r.means.end()) return std::nullopt;
  return it->second;
}

std::string row_start(const Cell& c) {
  std::string out = csv_field(c.name);
  for (const auto& [k, v] : c.params) out += "," + csv_field(v);
  return out;
}

std::string header_start(const Sweep& s) {
  std::string out = "cell";
  for (const auto& k : varied_keys(s)) out += "," + csv_field(k);
  return out;
}

}  // namespace

namespace {

/// Plan order (cell, then the seeds' order), whatever order the runs finished in:
/// the same sums, to the last bit, after a resume.
std::vector<RunResult> in_plan_order(const Sweep& s, std::vector<RunResult> rs) {
  std::map<uint64_t, std::size_t> seed_pos;
  for (std::size_t i = 0; i < s.seeds.size(); ++i) seed_pos[s.seeds[i]] = i;
  std::stable_sort(rs.begin(), rs.end(), [&](const RunResult& a, const RunResult& b) {
    return a.cell != b.cell ? a.cell < b.cell : seed_pos[a.seed] < seed_pos[b.seed];
  });
  return rs;
}

}  // namespace

std::string results_csv(const Sweep& s, const std::vector<Cell>& cs, std::vector<RunResult> rs) {
  rs = in_plan_order(s, std::move(rs));
  const auto names = measure_names(rs);
  std::string out = header_start(s) + ",seed,status,successful,coherent,disconnected_at";
  for (const auto& m : names) out += "," + csv_field(m);
  out += ",engine,run_dir\n";
  for (const auto& r : rs) {
    const Cell& c = cs.at(static_cast<std::size_t>(r.cell));
    out += row_start(c) + "," + std::to_string(r.seed) + "," + csv_field(r.status) + "," + (r.successful ? "1" : "0") +
           "," + (r.coherent ? "1" : "0") + "," + (r.disconnected_at ? std::to_string(*r.disconnected_at) : "");
    for (const auto& m : names) {
      const auto v = r.status == "completed" ? measure(r, m) : std::nullopt;
      out += "," + (v ? number(*v) : std::string());
    }
    out += "," + csv_field(r.engine) + "," + csv_field(r.run_dir) + "\n";
  }
  return out;
}

std::string cells_csv(const Sweep& s, const std::vector<Cell>& cs, const std::vector<RunResult>& unordered) {
  const auto rs = in_plan_order(s, unordered);
  const auto names = measure_names(rs);
  std::string out = header_start(s) + ",runs,n,failed,successful,success_share";
  for (const auto& m : names) {
    out += "," + csv_field(m + "_mean") + "," + csv_field(m + "_sd") + "," + csv_field(m + "_mean_successful") + "," +
           csv_field(m + "_sd_successful");
  }
  out += "\n";
  for (const auto& c : cs) {
    std::vector<const RunResult*> done;
    int failed = 0, k = 0;
    for (const auto& r : rs) {
      if (r.cell != c.index) continue;
      if (r.status == "completed") {
        done.push_back(&r);
        k += r.successful ? 1 : 0;
      } else {
        ++failed;
      }
    }
    const int n = static_cast<int>(done.size());
    out += row_start(c) + "," + std::to_string(s.seeds.size()) + "," + std::to_string(n) + "," + std::to_string(failed) +
           "," + std::to_string(k) + "," + (n > 0 ? number(static_cast<double>(k) / n) : std::string());
    for (const auto& m : names) {
      std::vector<double> all, ok;
      for (const auto* r : done) {
        if (const auto v = measure(*r, m)) {
          all.push_back(*v);
          if (r->successful) ok.push_back(*v);
        }
      }
      const auto a = moments(all), b = moments(ok);
      out += "," + (a.n ? number(a.mean) : "") + "," + (a.sd ? number(*a.sd) : "") + "," + (b.n ? number(b.mean) : "") +
             "," + (b.sd ? number(*b.sd) : "");
    }
    out += "\n";
  }
  return out;
}

}  // namespace swarm::sweep
