#include "monitor/core/run_state.hpp"

#include "common/run_folder.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace swarm::monitor {
namespace {

using nlohmann::json;

json number(double v) { return std::isnan(v) ? json(nullptr) : json(v); }
double number_from(const json& j) { return j.is_null() ? kNoValue : j.get<double>(); }

json numbers(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}
std::vector<double> numbers_from(const json& j) {
  std::vector<double> v;
  for (const auto& x : j) v.push_back(number_from(x));
  return v;
}

json optional_step(const std::optional<std::int64_t>& v) { return v ? json(*v) : json(nullptr); }
std::optional<std::int64_t> optional_step_from(const json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<std::int64_t>();
}

}  // namespace

std::string state_to_json(const MonitorState& s) {
  const auto& t = s.tracker;
  const auto& m = s.means;
  json j;
  j["version"] = s.version;
  j["run_id"] = s.run_id;
  j["columns"] = s.columns;
  j["snapshot_step"] = s.snapshot_step;
  j["last_row_step"] = s.last_row_step;
  j["last_pose_step"] = s.last_pose_step;
  j["samples"] = s.samples;
  j["final_seen"] = s.final_seen;
  j["resumes"] = s.resumes;
  j["tracker"] = {{"declared", t.declared},
                  {"declared_at", optional_step(t.declared_at)},
                  {"disconnected_since", optional_step(t.disconnected_since)},
                  {"last_steps", t.last_steps},
                  {"last_row_has_odometry", t.last_row_has_odometry},
                  {"start_centroid_y", number(t.start_centroid_y)},
                  {"mindist_baseline", numbers(t.mindist_baseline)}};
  j["means"] = {{"rows", m.rows},
                {"odometry_rows", m.odometry_rows},
                {"extra_names", m.extra_names},
                {"extra_sum", numbers(m.extra_sum)},
                {"extra_count", m.extra_count}};
  for (const auto& [name, sum] : m.value) j["means"][name] = sum;
  j["marks"] = {{"metrics_bytes", s.marks.metrics_bytes},
                {"poses_bytes", s.marks.poses_bytes},
                {"events_bytes", s.marks.events_bytes},
                {"events", s.marks.events}};
  j["startup_s"] = s.startup_s;
  j["wall_s"] = s.wall_s;
  j["dropped_messages"] = s.dropped_messages;
  j["wakes"] = s.wakes;
  // nlohmann writes the shortest text that reads back to the same double: a restored sum is the same sum.
  return j.dump(1) + "\n";
}

MonitorState state_from_json(const std::string& text) {
  MonitorState s;
  std::string field = "(document)";
  try {
    const json j = json::parse(text);
    auto get = [&](const json& parent, const char* key) -> const json& {
      field = key;
      return parent.at(key);
    };
    s.version = get(j, "version").get<int>();
    if (s.version != 1) throw std::runtime_error("unknown version " + std::to_string(s.version));
    s.run_id = get(j, "run_id").get<std::string>();
    s.columns = get(j, "columns").get<std::string>();
    s.snapshot_step = get(j, "snapshot_step").get<std::int64_t>();
    s.last_row_step = get(j, "last_row_step").get<std::int64_t>();
    // A state written before poses had their own interval: they came with the rows.
    s.last_pose_step = j.contains("last_pose_step") ? get(j, "last_pose_step").get<std::int64_t>() : s.last_row_step;
    s.samples = get(j, "samples").get<int>();
    s.final_seen = get(j, "final_seen").get<bool>();
    s.resumes = get(j, "resumes").get<int>();
    const json& t = get(j, "tracker");
    s.tracker.declared = get(t, "declared").get<bool>();
    s.tracker.declared_at = optional_step_from(get(t, "declared_at"));
    s.tracker.disconnected_since = optional_step_from(get(t, "disconnected_since"));
    s.tracker.last_steps = get(t, "last_steps").get<std::vector<std::uint64_t>>();
    s.tracker.last_row_has_odometry = get(t, "last_row_has_odometry").get<bool>();
    s.tracker.start_centroid_y = number_from(get(t, "start_centroid_y"));
    s.tracker.mindist_baseline = numbers_from(get(t, "mindist_baseline"));
    const json& m = get(j, "means");
    s.means.rows = get(m, "rows").get<int>();
    s.means.odometry_rows = get(m, "odometry_rows").get<int>();
    for (auto& [key, sum] : s.means.value) sum = get(m, key.c_str()).get<double>();
    s.means.extra_names = get(m, "extra_names").get<std::vector<std::string>>();
    s.means.extra_sum = numbers_from(get(m, "extra_sum"));
    s.means.extra_count = get(m, "extra_count").get<std::vector<int>>();
    const json& k = get(j, "marks");
    s.marks.metrics_bytes = get(k, "metrics_bytes").get<std::uint64_t>();
    s.marks.poses_bytes = get(k, "poses_bytes").get<std::uint64_t>();
    s.marks.events_bytes = get(k, "events_bytes").get<std::uint64_t>();
    s.marks.events = get(k, "events").get<std::int64_t>();
    s.startup_s = get(j, "startup_s").get<double>();
    s.wall_s = get(j, "wall_s").get<double>();
    s.dropped_messages = get(j, "dropped_messages").get<std::uint64_t>();
    s.wakes = get(j, "wakes").get<std::uint64_t>();
  } catch (const std::exception& e) {
    throw std::runtime_error("monitor state: field '" + field + "': " + e.what());
  }
  return s;
}

std::string state_path(const std::string& run_dir) {
  return run_folder::path(run_dir, run_folder::File::kMonitorState).string();
}

void save_state(const std::string& path, const MonitorState& s) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << state_to_json(s);
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  // rename() replaces the old state in one step: a reader (or a crash) sees the old or the new, never half.
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot replace " + path);
}

std::optional<MonitorState> load_state(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return state_from_json(ss.str());
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace swarm::monitor
