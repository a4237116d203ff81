// What the monitor does with one world snapshot, free of DDS: its events, the
// connectivity check, a metrics row and the poses when one is due, and the
// commit of that unit (recorder.hpp). The monitor's DDS edge feeds it the
// snapshots it reads; the floor benchmark (tests/bench/floor.cpp) feeds it
// snapshots of a World stepped in the same process.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "monitor/core/metrics.hpp"
#include "monitor/core/recorder.hpp"
#include "monitor/core/run_state.hpp"
#include "scenario/scenario.hpp"

namespace swarm::monitor {

/// One ground-truth snapshot of the world (idl WorldSnapshot).
struct Snapshot {
  std::int64_t step = 0;
  bool final = false;
  double startup_s = 0.0;
  double wall_s = 0.0;
  std::uint64_t dropped_messages = 0;
  std::uint64_t wakes = 0;
  std::vector<RobotSample> robots;
  std::vector<EventRow> events;  ///< the world's events since the previous snapshot
};

/// Called with every row of events.csv just before it is recorded.
using EventNote = std::function<void(const EventRow&)>;

/// Records `snap` as one unit: its events, a disconnection declared by this
/// check, a metrics row on a sample step (or the final one, once per step), the
/// poses on a pose_interval step and with every row, then updates `st` and commits. Returns the row recorded, if any.
std::optional<MetricsRow> record_snapshot(const scenario::Scenario& s, const Snapshot& snap, MetricsTracker& tracker,
                                          Recorder& rec, MonitorState& st, const EventNote& note = {});

/// Rows of run.sqlite's scenario table (Recorder::Options::scenario_rows).
std::vector<std::pair<std::string, std::string>> scenario_rows(const scenario::Scenario& s, const std::string& run_id,
                                                               const std::string& columns);

/// A run folder's id: its absolute path (the path as given when it has none).
std::string run_id_of(const std::string& dir);

}  // namespace swarm::monitor
