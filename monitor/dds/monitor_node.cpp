#include "monitor/dds/monitor_node.hpp"

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "dds/dds.hpp"
#include "monitor/core/intake.hpp"
#include "monitor/core/metrics.hpp"
#include "monitor/core/recorder.hpp"
#include "monitor/core/run_state.hpp"

namespace swarm::monitor {
namespace {

using Clock = std::chrono::steady_clock;
using wire::Entity;
using wire::TopicKind;

Snapshot snapshot_from(const swarm_wire_WorldSnapshot& m) {
  Snapshot snap;
  snap.step = m.step;
  snap.final = m.final;
  snap.startup_s = m.startup_s;
  snap.wall_s = m.wall_s;
  snap.dropped_messages = m.dropped_messages;
  snap.wakes = m.wakes;
  snap.robots.resize(m.robots._length);
  for (uint32_t i = 0; i < m.robots._length; ++i) {
    const auto& t = m.robots._buffer[i];
    auto& r = snap.robots[i];
    r.robot = t.robot;
    r.position = {t.x, t.y};
    r.theta = t.theta;
    r.alive = t.alive;
    r.motion = t.motion;
    r.state = t.state;
    r.red = t.red;
    r.group = t.group;
    r.degree = t.degree;
    r.insider = t.insider;
    r.outsider = t.outsider;
    r.beta = t.beta;
    r.steps[0] = t.steps_forward;
    r.steps[1] = t.steps_turn;
    r.steps[2] = t.steps_reverse;
    r.steps[3] = t.steps_stop;
  }
  for (uint32_t k = 0; k < m.events._length; ++k) {
    const auto& e = m.events._buffer[k];
    snap.events.push_back(EventRow{e.step, e.kind ? e.kind : "", e.robot, e.detail ? e.detail : ""});
  }
  return snap;
}

void publish(dds_entity_t writer, const MetricsRow& r) {
  swarm_wire_MetricsSample m{};
  m.step = r.step;
  m.robots = r.robots;
  m.alive = r.alive;
  m.components = r.components;
  m.largest = r.largest;
  m.connected = r.connected;
  m.coherent = r.coherent;
  m.edge_connectivity = r.edge_connectivity;
  m.vertex_connectivity = r.vertex_connectivity;
  m.area = r.area;
  m.area_per_robot = r.area_per_robot;
  m.area_upper = r.area_upper;
  m.area_lower = r.area_lower;
  m.centroid_x = r.centroid_x;
  m.centroid_y = r.centroid_y;
  m.beacon_distance = r.beacon_distance;
  m.axial_ratio = r.axial_ratio;
  m.forward = r.forward;
  m.turn = r.turn;
  m.reverse = r.reverse;
  m.stop = r.stop;
  wire::write(writer, m);
}

void publish_measures(dds_entity_t writer, std::int64_t step, std::vector<double> values) {
  swarm_wire_MeasuresSample m{};
  m.step = step;
  wire::borrow(m.values, values);
  wire::write(writer, m);
}

void publish_run_info(dds_entity_t writer, const std::string& run_id, const std::string& yaml,
                      const std::vector<Column>& columns, const std::string& status, const scenario::Scenario& s) {
  std::vector<char*> names;
  for (const auto& c : columns) names.push_back(const_cast<char*>(c.name.c_str()));
  swarm_wire_RunInfo m{};
  m.run_id = const_cast<char*>(run_id.c_str());
  m.scenario_yaml = const_cast<char*>(yaml.c_str());
  wire::borrow(m.columns, names);
  m.status = const_cast<char*>(status.c_str());
  m.steps = s.steps;
  m.sample_interval = s.sample_interval;
  wire::write(writer, m);
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json means_json(const RunMeans& m) {
  nlohmann::json j = {{"rows", m.rows}};
  for (const auto& [name, field] : kRunMeanFields) j[name] = number(m.*field);
  for (std::size_t i = 0; i < m.extra_names.size(); ++i) j[m.extra_names[i]] = number(m.extra_sum[i]);
  return j;
}

/// The step of the next snapshot the world publishes after `step` (world_node:
/// every check_interval and every sample_interval steps, and a final one).
std::int64_t next_snapshot_after(const scenario::Scenario& s, std::int64_t step) {
  if (step < 0) return 0;
  auto next_multiple = [&](std::int64_t k) { return (step / k + 1) * k; };
  return std::min({next_multiple(s.check_interval), next_multiple(s.sample_interval), s.steps});
}

}  // namespace

int run_monitor(const scenario::Scenario& s, const MonitorOptions& opt, const std::atomic<bool>& stop) {
  const MeasureSet measures = measures_for(s);
  const auto columns = metrics_columns(measures);
  const std::string yaml = scenario::to_yaml(s);
  const std::string run_id = run_id_of(opt.run_dir);
  std::string column_list;
  for (const auto& c : columns) column_list += (column_list.empty() ? "" : ",") + c.name;
  Recorder rec({opt.run_dir, measures, scenario_rows(s, run_id, column_list), opt.resume});

  MonitorState st;
  st.run_id = run_id;
  const bool resumed = rec.restored().has_value();
  if (resumed && rec.restored()->final_seen) {
    // Nothing to carry on; summary.json already has the launcher's last word.
    spdlog::info("monitor: {} is already recorded to its end", opt.run_dir);
    return 0;
  }
  if (resumed) {
    st = *rec.restored();
    ++st.resumes;
    spdlog::info("monitor: resuming {} after step {} ({} samples recorded)", opt.run_dir, st.snapshot_step,
                 st.samples);
    rec.event(EventRow{std::max<std::int64_t>(st.snapshot_step, 0), "monitor_restarted", -1,
                       "resumed after step " + std::to_string(st.snapshot_step) + " pid=" + std::to_string(getpid())});
    rec.commit(st);
  } else if (opt.resume) {
    spdlog::warn("monitor: --resume: {} has no monitor state, recording from the start", opt.run_dir);
  }
  MetricsTracker tracker(s, st.tracker);

  Entity pp = wire::make_participant(opt.domain, opt.lease_s);
  Entity t_snap = wire::make_topic(pp.get(), TopicKind::kSnapshot);
  Entity t_metrics = wire::make_topic(pp.get(), TopicKind::kMetrics);
  Entity t_info = wire::make_topic(pp.get(), TopicKind::kRunInfo);
  Entity t_measures = wire::make_topic(pp.get(), TopicKind::kMeasures);
  Entity snaps = wire::make_reader(pp.get(), t_snap.get(), TopicKind::kSnapshot, "");
  Entity metrics_writer = wire::make_writer(pp.get(), t_metrics.get(), TopicKind::kMetrics, "");
  Entity info_writer = wire::make_writer(pp.get(), t_info.get(), TopicKind::kRunInfo, "");
  Entity measures_writer = wire::make_writer(pp.get(), t_measures.get(), TopicKind::kMeasures, "");
  Entity t_event = wire::make_topic(pp.get(), TopicKind::kEvent);
  Entity event_writer = wire::make_writer(pp.get(), t_event.get(), TopicKind::kEvent, "");
  // Every row of events.csv, also on the stream.
  const EventNote publish_event = [&](const EventRow& e) {
    swarm_wire_RunEvent m{};
    m.step = e.step;
    m.kind = const_cast<char*>(e.kind.c_str());
    m.robot = e.robot;
    m.detail = const_cast<char*>(e.detail.c_str());
    wire::write(event_writer.get(), m);
  };
  auto note = [&](const EventRow& e) {
    publish_event(e);
    rec.event(e);
  };
  Entity waitset(dds_create_waitset(pp.get()), "dds_create_waitset");
  const dds_entity_t cond = wire::check(dds_create_readcondition(snaps.get(), DDS_ANY_STATE), "readcondition");
  wire::check(dds_waitset_attach(waitset.get(), cond, 0), "dds_waitset_attach");
  // Snapshots count only from the run's world (a second run on this domain by mistake is not it).
  wire::SenderCheck from_world(snaps.get(), wire::world_mark(wire::run_id_from_env()));
  bool world_seen = false;
  bool world_lost = false;
  auto status = [&]() -> const char* {
    if (st.final_seen) return st.last_row_step == s.steps ? "completed" : "interrupted";
    if (world_lost) return "world_lost";
    if (!world_seen && !stop) return "no_world";
    return "stopped";
  };
  publish_run_info(info_writer.get(), run_id, yaml, columns, "running", s);

  // A resumed monitor checks that its first snapshot is the one it missed first.
  std::optional<std::int64_t> expect_first;
  if (resumed) expect_first = next_snapshot_after(s, st.snapshot_step);
  const auto t_begin = Clock::now();
  // When the world's snapshot writer was last seen matched (a plain time, not an
  // optional: GCC 12 misreads the optional's state after inlining).
  auto last_matched = Clock::now();

  // Realtime: how far the record trails the world (its stepping wall time
  // against ours, from the first snapshot seen). A monitor that falls behind
  // says so in events and keeps going; nothing is lost (KEEP_ALL).
  std::optional<std::pair<Clock::time_point, double>> wall_anchor;
  bool behind = false;
  constexpr double kBehindS = 5.0;
  auto watch_lag = [&](std::int64_t step, double world_wall_s) {
    if (s.mode != scenario::Mode::kRealtime) return;
    if (!wall_anchor) wall_anchor.emplace(Clock::now(), world_wall_s);
    const double lag = std::chrono::duration<double>(Clock::now() - wall_anchor->first).count() -
                       (world_wall_s - wall_anchor->second);
    if (!behind && lag > kBehindS) {
      behind = true;
      note(EventRow{step, "monitor_behind", -1, fmt::format("recording {:.1f} s behind the world", lag)});
    } else if (behind && lag < kBehindS / 2) {
      behind = false;
      note(EventRow{step, "monitor_caught_up", -1, fmt::format("recording {:.1f} s behind the world", lag)});
    }
  };

  while (!stop && !st.final_seen) {
    dds_attach_t xs[1];
    wire::check(dds_waitset_wait(waitset.get(), xs, 1, DDS_MSECS(500)), "dds_waitset_wait");
    const int taken = wire::take_each<swarm_wire_WorldSnapshot>(snaps.get(), 8, [&](const swarm_wire_WorldSnapshot& m, const dds_sample_info_t& info) {
      if (!info.valid_data || st.final_seen) return;
      if (!from_world.accepts(info)) return;
      if (!world_seen) last_matched = Clock::now();
      world_seen = true;
      // Already recorded (a resumed monitor is replayed the world's recent
      // snapshots); a final snapshot at the last recorded step still ends the run.
      if (m.step < st.snapshot_step || (m.step == st.snapshot_step && !m.final)) return;
      if (expect_first) {
        if (m.step > *expect_first) {
          note(EventRow{m.step, "monitor_gap", -1,
                             "snapshots after step " + std::to_string(st.snapshot_step) + " before step " +
                                 std::to_string(m.step) + " were not received"});
          spdlog::warn("monitor: snapshots from step {} to {} were missed", *expect_first, m.step);
        }
        expect_first.reset();
      }
      watch_lag(m.step, m.wall_s);
      const auto row = record_snapshot(s, snapshot_from(m), tracker, rec, st, publish_event);
      // Published once recorded: what a watcher sees is on disk.
      if (row) {
        publish(metrics_writer.get(), *row);
        publish_measures(measures_writer.get(), row->step, metrics_numbers(*row, measures));
      }
    });
    if (!world_seen && Clock::now() - t_begin > std::chrono::duration<double>(opt.world_timeout_s)) {
      spdlog::error("monitor: no world appeared within {} s", opt.world_timeout_s);
      break;
    }
    // Snapshots still queued here came from the world, gone or not: record them
    // first (a world that has ended waited for them to arrive before it exited).
    if (world_seen && !st.final_seen && taken == 0) {
      dds_subscription_matched_status_t ms;
      wire::check(dds_get_subscription_matched_status(snaps.get(), &ms), "matched status");
      // A starved host can let a lease lapse for a moment: the world is lost only
      // when it stays away for world_grace_s.
      const auto now = Clock::now();
      if (ms.current_count > 0) last_matched = now;
      if (now - last_matched > std::chrono::duration<double>(opt.world_grace_s)) {
        world_lost = true;
        note(EventRow{st.last_row_step, "world_lost", -1, "the world server disappeared"});
        rec.commit(st);
        break;
      }
    }
  }

  RunMeans means = st.means;
  means.finish();
  const std::int64_t done = st.last_row_step < 0 ? 0 : st.last_row_step;
  const bool completed = st.final_seen && st.last_row_step == s.steps;
  nlohmann::json j;
  j["rejected_messages"] = {{"swarm_snapshot", from_world.rejected()}};
  j["robots"] = s.robots;
  j["steps"] = s.steps;
  j["steps_done"] = done;
  j["seed"] = s.seed;
  j["mode"] = scenario::to_string(s.mode);
  j["algorithm"] = scenario::to_string(s.algorithm);
  j["completed"] = completed;
  j["coherent"] = tracker.coherent();
  j["successful"] = completed && tracker.coherent();
  j["disconnected_at"] = tracker.declared_at() ? nlohmann::json(*tracker.declared_at()) : nlohmann::json(nullptr);
  j["samples"] = st.samples;
  j["startup_s"] = st.startup_s;
  j["world_wall_s"] = st.wall_s;
  j["dropped_messages"] = st.dropped_messages;
  j["agent_wakes"] = st.wakes;
  if (s.mode == scenario::Mode::kRealtime && st.wall_s > 0 && done > 0) {
    const double rate = 1000.0 / s.step_ms * s.time_scale;
    j["real_time_factor"] = static_cast<double>(done) / st.wall_s / rate;
  }
  j["world_lost"] = world_lost;
  j["monitor_restarts"] = st.resumes;
  j["metrics_columns"] = column_list;
  j["means"] = means_json(means);
  {
    std::ofstream out(opt.run_dir + "/summary.json.tmp");
    out << j.dump(2) << '\n';
  }
  std::rename((opt.run_dir + "/summary.json.tmp").c_str(), (opt.run_dir + "/summary.json").c_str());

  publish_run_info(info_writer.get(), run_id, yaml, columns, status(), s);
  dds_wait_for_acks(metrics_writer.get(), DDS_SECS(1));
  dds_wait_for_acks(info_writer.get(), DDS_SECS(1));
  if (world_lost) return 4;
  return st.final_seen || stop ? 0 : 3;
}

}  // namespace swarm::monitor
