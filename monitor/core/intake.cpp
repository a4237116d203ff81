#include "monitor/core/intake.hpp"

#include <filesystem>

namespace swarm::monitor {

std::optional<MetricsRow> record_snapshot(const scenario::Scenario& s, const Snapshot& snap, MetricsTracker& tracker,
                                          Recorder& rec, MonitorState& st, const EventNote& note) {
  auto event = [&](const EventRow& e) {
    if (note) note(e);
    rec.event(e);
  };
  for (const auto& e : snap.events) event(e);
  if (auto declared = tracker.check(snap.step, snap.robots)) {
    event(EventRow{*declared, "disconnection_declared", -1,
                   "disconnected for more than " + std::to_string(s.coherence_steps()) + " steps"});
  }
  std::optional<MetricsRow> row;
  if ((snap.step % s.sample_interval == 0 || snap.final) && snap.step != st.last_row_step) {
    row = tracker.row(snap.step, snap.robots);
    rec.sample(*row);
    if (row->coherent) st.means.add(*row, tracker.last_row_has_odometry(), tracker.measures());
    ++st.samples;
    st.last_row_step = snap.step;
  }
  // Poses at their own interval (pose_interval), and with every metrics row.
  if ((snap.step % s.pose_interval == 0 || row) && snap.step != st.last_pose_step) {
    rec.poses(snap.step, snap.robots);
    st.last_pose_step = snap.step;
  }
  st.snapshot_step = snap.step;
  st.startup_s = snap.startup_s;
  st.wall_s = snap.wall_s;
  st.dropped_messages = snap.dropped_messages;
  st.wakes = snap.wakes;
  st.final_seen = snap.final;
  st.tracker = tracker.state();
  rec.commit(st);
  return row;
}

std::vector<std::pair<std::string, std::string>> scenario_rows(const scenario::Scenario& s, const std::string& run_id,
                                                               const std::string& columns) {
  return {{"yaml", scenario::to_yaml(s)},
          {"run_id", run_id},
          {"robots", std::to_string(s.robots)},
          {"steps", std::to_string(s.steps)},
          {"seed", std::to_string(s.seed)},
          {"mode", scenario::to_string(s.mode)},
          {"algorithm", scenario::to_string(s.algorithm)},
          {"sample_interval", std::to_string(s.sample_interval)},
          {"check_interval", std::to_string(s.check_interval)},
          {"comm_range", std::to_string(s.comm_range)},
          {"columns", columns}};
}

std::string run_id_of(const std::string& dir) {
  std::error_code ec;
  const auto p = std::filesystem::canonical(dir, ec);
  return ec ? dir : p.string();
}

}  // namespace swarm::monitor
