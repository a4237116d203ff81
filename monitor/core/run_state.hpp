// What a monitor must remember to carry on a run after it was killed
// (monitor --resume): the measures' memory, the run means so far, and where
// each record file ended when the last snapshot was fully recorded. Saved as
// RUN_DIR/monitor.state (JSON), atomically (write, then rename) after every
// snapshot, so that it always describes a consistent cut of the record.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "monitor/core/metrics.hpp"

namespace swarm::monitor {

/// Sizes of the record when a snapshot was fully recorded.
struct RecordMarks {
  std::uint64_t metrics_bytes = 0;  ///< size of metrics.csv
  std::uint64_t poses_bytes = 0;    ///< size of poses.csv
  std::uint64_t events_bytes = 0;   ///< size of events.csv
  std::int64_t events = 0;          ///< event rows in events.csv (the next event's seq in run.sqlite)
  bool operator==(const RecordMarks&) const = default;
};

struct MonitorState {
  int version = 1;
  std::string run_id;
  std::string columns;                ///< metrics.csv's header line: a resume with other columns is refused
  std::int64_t snapshot_step = -1;    ///< the last snapshot fully recorded (-1: none yet)
  std::int64_t last_row_step = -1;    ///< the step of the last metrics row (-1: none yet)
  std::int64_t last_pose_step = -1;   ///< the step of the last poses of poses.csv (-1: none yet)
  int samples = 0;                    ///< metrics rows so far
  bool final_seen = false;            ///< the world's final snapshot was recorded
  int resumes = 0;                    ///< times a monitor carried this record on (--resume)
  TrackerState tracker;
  RunMeans means;                     ///< running sums (RunMeans::finish() not applied)
  RecordMarks marks;
  // The world's counters in the last snapshot, for summary.json.
  double startup_s = 0.0;
  double wall_s = 0.0;
  std::uint64_t dropped_messages = 0;
  std::uint64_t wakes = 0;
};

/// JSON text of a state, and back. NaN values travel as null. Throws
/// std::runtime_error naming the field on malformed text.
std::string state_to_json(const MonitorState& s);
MonitorState state_from_json(const std::string& text);

/// The state file of a run folder.
std::string state_path(const std::string& run_dir);
/// Writes `s` to `path` atomically (a temporary file renamed over it). Throws.
void save_state(const std::string& path, const MonitorState& s);
/// Reads the state file; nullopt when there is none. Throws when it is malformed.
std::optional<MonitorState> load_state(const std::string& path);

}  // namespace swarm::monitor
