#include "monitor/dds/monitor_node.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <optional>

#include "dds/dds.hpp"
#include "monitor/core/metrics.hpp"
#include "monitor/core/recorder.hpp"

namespace swarm::monitor {
namespace {

using Clock = std::chrono::steady_clock;
using wire::Entity;
using wire::TopicKind;

std::vector<RobotSample> samples_from(const swarm_wire_WorldSnapshot& m) {
  std::vector<RobotSample> out(m.robots._length);
  for (uint32_t i = 0; i < m.robots._length; ++i) {
    const auto& t = m.robots._buffer[i];
    auto& r = out[i];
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
    r.steps[0] = t.steps_forward;
    r.steps[1] = t.steps_turn;
    r.steps[2] = t.steps_reverse;
    r.steps[3] = t.steps_stop;
  }
  return out;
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

nlohmann::json means_json(const RunMeans& m) {
  return {{"rows", m.rows},
          {"edge_connectivity", m.edge_connectivity},
          {"vertex_connectivity", m.vertex_connectivity},
          {"area", m.area},
          {"area_per_robot", m.area_per_robot},
          {"area_upper", m.area_upper},
          {"area_lower", m.area_lower},
          {"largest", m.largest},
          {"components", m.components},
          {"forward", m.forward},
          {"turn", m.turn},
          {"reverse", m.reverse},
          {"stop", m.stop},
          {"axial_ratio", m.axial_ratio},
          {"beacon_distance", m.beacon_distance}};
}

}  // namespace

int run_monitor(const scenario::Scenario& s, const MonitorOptions& opt, const std::atomic<bool>& stop) {
  Entity pp = wire::make_participant(opt.domain, opt.lease_s);
  Entity t_snap = wire::make_topic(pp.get(), TopicKind::kSnapshot);
  Entity t_metrics = wire::make_topic(pp.get(), TopicKind::kMetrics);
  Entity snaps = wire::make_reader(pp.get(), t_snap.get(), TopicKind::kSnapshot, "");
  Entity metrics_writer = wire::make_writer(pp.get(), t_metrics.get(), TopicKind::kMetrics, "");
  Entity waitset(dds_create_waitset(pp.get()), "dds_create_waitset");
  const dds_entity_t cond = wire::check(dds_create_readcondition(snaps.get(), DDS_ANY_STATE), "readcondition");
  wire::check(dds_waitset_attach(waitset.get(), cond, 0), "dds_waitset_attach");

  Recorder rec(opt.run_dir);
  MetricsTracker tracker(s);
  RunMeans means;
  bool final_seen = false;
  bool world_seen = false;
  bool world_lost = false;
  std::int64_t last_step = -1;
  double startup_s = 0.0;
  double wall_s = 0.0;
  std::uint64_t dropped = 0;
  std::uint64_t wakes = 0;
  int samples = 0;
  const auto t_begin = Clock::now();
  std::optional<Clock::time_point> unmatched_since;

  while (!stop && !final_seen) {
    dds_attach_t xs[1];
    wire::check(dds_waitset_wait(waitset.get(), xs, 1, DDS_MSECS(500)), "dds_waitset_wait");
    wire::take_each<swarm_wire_WorldSnapshot>(snaps.get(), 8, [&](const swarm_wire_WorldSnapshot& m, const dds_sample_info_t& info) {
      if (!info.valid_data || final_seen) return;
      world_seen = true;
      const auto robots = samples_from(m);
      for (uint32_t k = 0; k < m.events._length; ++k) {
        const auto& e = m.events._buffer[k];
        rec.event(EventRow{e.step, e.kind ? e.kind : "", e.robot, e.detail ? e.detail : ""});
      }
      if (auto declared = tracker.check(m.step, robots)) {
        rec.event(EventRow{*declared, "disconnection_declared", -1,
                           "disconnected for more than " + std::to_string(s.coherence_steps()) + " steps"});
      }
      if (m.step % s.sample_interval == 0 || m.final) {
        if (m.step != last_step) {
          const auto row = tracker.row(m.step, robots);
          rec.metrics(row);
          rec.poses(m.step, robots);
          publish(metrics_writer.get(), row);
          if (row.coherent) means.add(row, tracker.last_row_has_odometry());
          ++samples;
          last_step = m.step;
        }
      }
      startup_s = m.startup_s;
      wall_s = m.wall_s;
      dropped = m.dropped_messages;
      wakes = m.wakes;
      if (m.final) final_seen = true;
    });
    if (!world_seen && Clock::now() - t_begin > std::chrono::duration<double>(opt.world_timeout_s)) {
      spdlog::error("monitor: no world appeared within {} s", opt.world_timeout_s);
      break;
    }
    if (world_seen && !final_seen) {
      dds_subscription_matched_status_t st;
      wire::check(dds_get_subscription_matched_status(snaps.get(), &st), "matched status");
      // A starved host can let a lease lapse for a moment: the world is lost only
      // when it stays away for world_grace_s.
      if (st.current_count > 0) unmatched_since.reset();
      else if (!unmatched_since) unmatched_since = Clock::now();
      if (unmatched_since && Clock::now() - *unmatched_since > std::chrono::duration<double>(opt.world_grace_s)) {
        world_lost = true;
        rec.event(EventRow{last_step, "world_lost", -1, "the world server disappeared"});
        break;
      }
    }
  }

  means.finish();
  nlohmann::json j;
  j["robots"] = s.robots;
  j["steps"] = s.steps;
  j["steps_done"] = last_step < 0 ? 0 : last_step;
  j["seed"] = s.seed;
  j["mode"] = scenario::to_string(s.mode);
  j["algorithm"] = scenario::to_string(s.algorithm);
  j["completed"] = final_seen && last_step == s.steps;
  j["coherent"] = tracker.coherent();
  j["successful"] = final_seen && last_step == s.steps && tracker.coherent();
  j["disconnected_at"] = tracker.declared_at() ? nlohmann::json(*tracker.declared_at()) : nlohmann::json(nullptr);
  j["samples"] = samples;
  j["startup_s"] = startup_s;
  j["world_wall_s"] = wall_s;
  j["dropped_messages"] = dropped;
  j["agent_wakes"] = wakes;
  if (s.mode == scenario::Mode::kRealtime && wall_s > 0 && last_step > 0) {
    const double rate = 1000.0 / s.step_ms * s.time_scale;
    j["real_time_factor"] = static_cast<double>(last_step) / wall_s / rate;
  }
  j["world_lost"] = world_lost;
  j["means"] = means_json(means);
  {
    std::ofstream out(opt.run_dir + "/summary.json.tmp");
    out << j.dump(2) << '\n';
  }
  std::rename((opt.run_dir + "/summary.json.tmp").c_str(), (opt.run_dir + "/summary.json").c_str());
  dds_wait_for_acks(metrics_writer.get(), DDS_SECS(1));
  if (world_lost) return 4;
  return final_seen || stop ? 0 : 3;
}

}  // namespace swarm::monitor
