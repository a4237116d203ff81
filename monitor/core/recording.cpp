#include "monitor/core/recording.hpp"

#include "common/run_folder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace swarm::monitor {
namespace {

std::string join_names(const std::vector<Column>& columns) {
  std::string list;
  for (const auto& c : columns) list += (list.empty() ? "" : ",") + c.name;
  return list;
}

Recorder::Options recorder_options(const scenario::Scenario& s, const std::string& dir, bool resume) {
  const MeasureSet measures = measures_for(s);
  return {dir, measures, scenario_rows(s, run_id_of(dir), join_names(metrics_columns(measures))), resume};
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json means_json(const RunMeans& m) {
  nlohmann::json j = {{"rows", m.rows}};
  for (const auto& [name, mean] : m.value) j[name] = number(mean);
  for (std::size_t i = 0; i < m.extra_names.size(); ++i) j[m.extra_names[i]] = number(m.extra_sum[i]);
  return j;
}

}  // namespace

std::int64_t next_snapshot_after(const scenario::Scenario& s, std::int64_t step) {
  if (step < 0) return 0;
  auto next_multiple = [&](std::int64_t k) { return (step / k + 1) * k; };
  return std::min({next_multiple(s.check_interval), next_multiple(s.sample_interval), s.steps});
}

Recording::Recording(const scenario::Scenario& s, const Options& o)
    : s_(s),
      opt_(o),
      measures_(measures_for(s)),
      columns_(metrics_columns(measures_)),
      column_list_(join_names(columns_)),
      run_id_(run_id_of(o.run_dir)),
      rec_(recorder_options(s, o.run_dir, o.resume)),
      st_(rec_.restored().value_or(MonitorState{})),
      tracker_(s, st_.tracker) {
  if (!rec_.restored()) {
    st_.run_id = run_id_;
    return;
  }
  resumed_ = true;
  if (st_.final_seen) {
    // Nothing to carry on; summary.json already has the launcher's last word.
    already_complete_ = true;
    return;
  }
  ++st_.resumes;
  rec_.event(EventRow{std::max<std::int64_t>(st_.snapshot_step, 0), "monitor_restarted", -1,
                      "resumed after step " + std::to_string(st_.snapshot_step) + " pid=" + std::to_string(o.pid)});
  rec_.commit(st_);
  expect_first_ = next_snapshot_after(s_, st_.snapshot_step);
}

void Recording::note(Recorded& out, const EventRow& e) {
  out.events.push_back(e);
  rec_.event(e);
}

void Recording::watch_lag(Recorded& out, std::int64_t step, double world_wall_s, double now_s) {
  if (s_.mode != scenario::Mode::kRealtime) return;
  if (!wall_anchor_) wall_anchor_.emplace(now_s, world_wall_s);
  const double lag = (now_s - wall_anchor_->first) - (world_wall_s - wall_anchor_->second);
  char detail[64];
  std::snprintf(detail, sizeof detail, "recording %.1f s behind the world", lag);
  if (!behind_ && lag > kBehindS) {
    behind_ = true;
    note(out, EventRow{step, "monitor_behind", -1, detail});
  } else if (behind_ && lag < kBehindS / 2) {
    behind_ = false;
    note(out, EventRow{step, "monitor_caught_up", -1, detail});
  }
}

Recorded Recording::on_snapshot(const Snapshot& snap, double now_s) {
  Recorded out;
  if (finished()) return out;
  if (!world_seen_) last_matched_s_ = now_s;
  world_seen_ = true;
  if (snap.step < st_.snapshot_step || (snap.step == st_.snapshot_step && !snap.final)) return out;
  if (expect_first_) {
    if (snap.step > *expect_first_) {
      note(out, EventRow{snap.step, "monitor_gap", -1,
                         "snapshots after step " + std::to_string(st_.snapshot_step) + " before step " +
                             std::to_string(snap.step) + " were not received"});
    }
    expect_first_.reset();
  }
  watch_lag(out, snap.step, snap.wall_s, now_s);
  out.row = record_snapshot(s_, snap, tracker_, rec_, st_, [&](const EventRow& e) { out.events.push_back(e); });
  return out;
}

Recorded Recording::after_wait(double now_s, bool took_any, bool world_matched) {
  Recorded out;
  if (finished()) return out;
  if (!world_seen_) {
    if (now_s > opt_.world_timeout_s) no_world_ = true;
    return out;
  }
  // Snapshots still queued came from the world, gone or not: they are recorded
  // first (a world that has ended waited for them to arrive before it exited).
  if (took_any) return out;
  // A starved host can let a lease lapse for a moment: the world is lost only
  // when it stays away for world_grace_s.
  if (world_matched) last_matched_s_ = now_s;
  if (now_s - last_matched_s_ > opt_.world_grace_s) {
    world_lost_ = true;
    note(out, EventRow{st_.last_row_step, "world_lost", -1, "the world server disappeared"});
    rec_.commit(st_);
  }
  return out;
}

std::string Recording::status(bool stopped) const {
  if (st_.final_seen) return st_.last_row_step == s_.steps ? "completed" : "interrupted";
  if (world_lost_) return "world_lost";
  if (!world_seen_ && !stopped) return "no_world";
  return "stopped";
}

int Recording::exit_code(bool stopped) const {
  if (world_lost_) return 4;
  return st_.final_seen || stopped ? 0 : 3;
}

std::string Recording::summary(std::uint64_t rejected_snapshots) const {
  RunMeans means = st_.means;
  means.finish();
  const std::int64_t done = st_.last_row_step < 0 ? 0 : st_.last_row_step;
  const bool completed = st_.final_seen && st_.last_row_step == s_.steps;
  nlohmann::json j;
  j["rejected_messages"] = {{"swarm_snapshot", rejected_snapshots}};
  j["robots"] = s_.robots;
  j["steps"] = s_.steps;
  j["steps_done"] = done;
  j["seed"] = s_.seed;
  j["mode"] = scenario::to_string(s_.mode);
  j["algorithm"] = scenario::to_string(s_.algorithm);
  j["completed"] = completed;
  j["coherent"] = tracker_.coherent();
  j["successful"] = completed && tracker_.coherent();
  j["disconnected_at"] = tracker_.declared_at() ? nlohmann::json(*tracker_.declared_at()) : nlohmann::json(nullptr);
  j["samples"] = st_.samples;
  j["startup_s"] = st_.startup_s;
  j["world_wall_s"] = st_.wall_s;
  j["dropped_messages"] = st_.dropped_messages;
  j["agent_wakes"] = st_.wakes;
  if (s_.mode == scenario::Mode::kRealtime && st_.wall_s > 0 && done > 0) {
    const double rate = 1000.0 / s_.step_ms * s_.time_scale;
    j["real_time_factor"] = static_cast<double>(done) / st_.wall_s / rate;
  }
  j["world_lost"] = world_lost_;
  j["monitor_restarts"] = st_.resumes;
  j["metrics_columns"] = column_list_;
  j["means"] = means_json(means);
  return j.dump(2) + "\n";
}

void Recording::write_summary(std::uint64_t rejected_snapshots) const {
  // Whole or absent (a full disk leaves no summary): the run folder's one writer of it.
  run_folder::write_summary(opt_.run_dir, nlohmann::json::parse(summary(rejected_snapshots)));
}

void add_event(const scenario::Scenario& s, const std::string& run_dir, const EventRow& e) {
  Recorder rec(recorder_options(s, run_dir, true));
  MonitorState st = rec.restored().value_or(MonitorState{});
  if (!rec.restored()) st.run_id = run_id_of(run_dir);
  rec.event(e);
  rec.commit(st);
}

}  // namespace swarm::monitor
