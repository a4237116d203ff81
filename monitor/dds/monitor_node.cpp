#include "monitor/dds/monitor_node.hpp"

#include <unistd.h>

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "dds/dds.hpp"
#include "monitor/core/intake.hpp"
#include "monitor/core/metrics.hpp"
#include "monitor/core/recording.hpp"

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
    r.heard = wire::copy_sequence<int>(t.heard);
  }
  for (uint32_t k = 0; k < m.events._length; ++k) {
    const auto& e = m.events._buffer[k];
    snap.events.push_back(EventRow{e.step, e.kind ? e.kind : "", e.robot, e.detail ? e.detail : ""});
  }
  return snap;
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

void publish_event(dds_entity_t writer, const EventRow& e) {
  swarm_wire_RunEvent m{};
  m.step = e.step;
  m.kind = const_cast<char*>(e.kind.c_str());
  m.robot = e.robot;
  m.detail = const_cast<char*>(e.detail.c_str());
  wire::write(writer, m);
}

/// The monitor's writers and its reader of snapshots.
struct Wires {
  Entity pp, t_snap, t_info, t_measures, t_event;
  Entity snaps, info, measures, events, waitset;
  explicit Wires(const MonitorOptions& opt)
      : pp(wire::make_participant(opt.domain, opt.lease_s)),
        t_snap(wire::make_topic(pp.get(), TopicKind::kSnapshot)),
        t_info(wire::make_topic(pp.get(), TopicKind::kRunInfo)),
        t_measures(wire::make_topic(pp.get(), TopicKind::kMeasures)),
        t_event(wire::make_topic(pp.get(), TopicKind::kEvent)),
        snaps(wire::make_reader(pp.get(), t_snap.get(), TopicKind::kSnapshot, "")),
        info(wire::make_writer(pp.get(), t_info.get(), TopicKind::kRunInfo, "")),
        measures(wire::make_writer(pp.get(), t_measures.get(), TopicKind::kMeasures, "")),
        events(wire::make_writer(pp.get(), t_event.get(), TopicKind::kEvent, "")),
        waitset(dds_create_waitset(pp.get()), "dds_create_waitset") {
    const dds_entity_t cond = wire::check(dds_create_readcondition(snaps.get(), DDS_ANY_STATE), "readcondition");
    wire::check(dds_waitset_attach(waitset.get(), cond, 0), "dds_waitset_attach");
  }
  bool world_matched() const {
    dds_subscription_matched_status_t ms;
    wire::check(dds_get_subscription_matched_status(snaps.get(), &ms), "matched status");
    return ms.current_count > 0;
  }
};

/// Publishes what the recording core recorded: every events.csv row, then the row
/// and its measures (published once recorded: what a watcher sees is on disk).
void publish(const Wires& w, const Recording& rec, const Recorded& r) {
  for (const auto& e : r.events) {
    publish_event(w.events.get(), e);
    if (e.kind == "monitor_gap") spdlog::warn("monitor: {}", e.detail);
  }
  if (r.row) {
    publish_measures(w.measures.get(), r.row->step, metrics_numbers(*r.row, rec.measures()));
  }
}

}  // namespace

int run_monitor(const scenario::Scenario& s, const MonitorOptions& opt, const std::atomic<bool>& stop) {
  Recording rec(s, {opt.run_dir, opt.resume, static_cast<long>(getpid()), opt.world_timeout_s, opt.world_grace_s});
  if (rec.already_complete()) {
    spdlog::info("monitor: {} is already recorded to its end", opt.run_dir);
    return 0;
  }
  if (rec.resumed()) {
    spdlog::info("monitor: resuming {} after step {} ({} samples recorded)", opt.run_dir, rec.state().snapshot_step,
                 rec.state().samples);
  } else if (opt.resume) {
    spdlog::warn("monitor: --resume: {} has no monitor state, recording from the start", opt.run_dir);
  }
  const std::string yaml = scenario::to_yaml(s);
  const auto t_wait = Clock::now();
  std::error_code ec;
  while (!opt.after.empty() && !stop && !std::filesystem::exists(opt.after, ec) &&
         Clock::now() - t_wait < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  Wires w(opt);
  // Snapshots count only from the run's world (a second run on this domain by mistake is not it).
  wire::SenderCheck from_world(w.snaps.get(), wire::run_key_from_env(), wire::kWorldRole);
  publish_run_info(w.info.get(), rec.run_id(), yaml, rec.columns(), "running", s);
  const auto t_begin = Clock::now();
  auto now_s = [&] { return std::chrono::duration<double>(Clock::now() - t_begin).count(); };
  while (!stop && !rec.finished()) {
    dds_attach_t xs[1];
    wire::check(dds_waitset_wait(w.waitset.get(), xs, 1, DDS_MSECS(500)), "dds_waitset_wait");
    const int taken = wire::take_each<swarm_wire_WorldSnapshot>(
        w.snaps.get(), 8, [&](const swarm_wire_WorldSnapshot& m, const dds_sample_info_t& info) {
          if (!info.valid_data || rec.finished() || !from_world.accepts(info)) return;
          publish(w, rec, rec.on_snapshot(snapshot_from(m), now_s()));
        });
    const bool matched = taken == 0 && rec.world_seen() && !rec.finished() && w.world_matched();
    publish(w, rec, rec.after_wait(now_s(), taken > 0, matched));
  }
  if (rec.no_world()) spdlog::error("monitor: no world appeared within {} s", opt.world_timeout_s);
  rec.write_summary(from_world.rejected());
  publish_run_info(w.info.get(), rec.run_id(), yaml, rec.columns(), rec.status(stop), s);
  dds_wait_for_acks(w.measures.get(), DDS_SECS(1));
  dds_wait_for_acks(w.info.get(), DDS_SECS(1));
  return rec.exit_code(stop);
}

}  // namespace swarm::monitor
