// The monitor's recording rules, free of DDS and of the clock (the monitor's
// pump, monitor/dds/monitor_node.cpp, reads snapshots and the time and hands
// them in): which snapshots are recorded, a gap after a resume, a record that
// trails a realtime world (monitor_behind / monitor_caught_up), a world that
// never came or went away (world_lost), the run's status and exit code, and
// summary.json at the end. Every call returns what it recorded, for the pump
// to publish.
//
// The monitor is the only writer of the run record. add_event() is how another
// part of the run (the launcher's run_failed) has a row added once the monitor
// has ended: `monitor --add-event` (monitor/main.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "monitor/core/intake.hpp"
#include "monitor/core/metrics.hpp"
#include "monitor/core/recorder.hpp"
#include "monitor/core/run_state.hpp"
#include "scenario/scenario.hpp"

namespace swarm::monitor {

/// What one call recorded: events.csv rows (in order) and the metrics row, if any.
struct Recorded {
  std::vector<EventRow> events;
  std::optional<MetricsRow> row;
};

class Recording {
 public:
  struct Options {
    std::string run_dir;
    bool resume = false;             ///< carry on run_dir's record (monitor --resume)
    long pid = 0;                    ///< named in monitor_restarted
    double world_timeout_s = 180.0;  ///< give up when no world appears for this long
    double world_grace_s = 10.0;     ///< the world is lost after this long unmatched
  };
  /// Seconds the record may trail a realtime world before monitor_behind (caught up below half).
  static constexpr double kBehindS = 5.0;

  /// Opens the record (fresh, or resumed: then monitor_restarted is recorded
  /// and committed, unless the record already reached its end). Throws
  /// std::runtime_error as Recorder does.
  Recording(const scenario::Scenario& s, const Options& o);

  /// A resumed record that already holds the final snapshot: nothing to do.
  bool already_complete() const { return already_complete_; }
  bool resumed() const { return resumed_; }
  /// The run is over for the monitor: final snapshot recorded, world lost, or no world came.
  bool finished() const { return st_.final_seen || world_lost_ || no_world_; }

  /// One snapshot from the run's world, read at `now_s` (the pump's clock, seconds).
  /// Snapshots already recorded (a resumed monitor is replayed the world's recent
  /// ones) and any after the end are skipped; a final snapshot at the last
  /// recorded step still ends the run.
  Recorded on_snapshot(const Snapshot& snap, double now_s);
  /// The end of one wait for snapshots, at `now_s` (seconds since the monitor
  /// started waiting); `took_any`: the wait brought samples; `world_matched`:
  /// the world's snapshot writer is matched now (asked only after a wait that
  /// took none). No world within world_timeout_s: the run has no world. A world
  /// seen, then unmatched for world_grace_s after a wait that took nothing:
  /// world_lost (recorded and committed). So snapshots still queued when the
  /// world went are all recorded before it is declared lost.
  Recorded after_wait(double now_s, bool took_any, bool world_matched);

  /// completed / interrupted (final seen), world_lost, no_world, stopped.
  std::string status(bool stopped) const;
  /// 0 done (or stopped), 3 no world appeared, 4 the world was lost.
  int exit_code(bool stopped) const;
  /// summary.json's text; `rejected_snapshots`: snapshots refused as not the run's world's.
  std::string summary(std::uint64_t rejected_snapshots) const;
  /// Writes summary() to RUN_DIR/summary.json atomically.
  void write_summary(std::uint64_t rejected_snapshots) const;

  const MonitorState& state() const { return st_; }
  const MeasureSet& measures() const { return measures_; }
  const std::vector<Column>& columns() const { return columns_; }
  /// The run folder's id (run_id_of(run_dir)), as run.sqlite and RunInfo name it.
  const std::string& run_id() const { return run_id_; }
  bool world_seen() const { return world_seen_; }
  bool world_lost() const { return world_lost_; }
  bool no_world() const { return no_world_; }
  /// The step of the first snapshot a resumed monitor expects (nullopt once checked or when fresh).
  std::optional<std::int64_t> expected_first() const { return expect_first_; }

 private:
  void note(Recorded& out, const EventRow& e);
  void watch_lag(Recorded& out, std::int64_t step, double world_wall_s, double now_s);

  scenario::Scenario s_;
  Options opt_;
  MeasureSet measures_;
  std::vector<Column> columns_;
  std::string column_list_;
  std::string run_id_;
  Recorder rec_;
  MonitorState st_;
  MetricsTracker tracker_;
  bool already_complete_ = false;
  bool resumed_ = false;
  bool world_seen_ = false;
  bool world_lost_ = false;
  bool no_world_ = false;
  double last_matched_s_ = 0.0;
  std::optional<std::int64_t> expect_first_;
  std::optional<std::pair<double, double>> wall_anchor_;  ///< (our time, the world's wall time) at the first snapshot
  bool behind_ = false;
};

/// The step of the next snapshot the world publishes after `step` (world_node:
/// every check_interval and every sample_interval steps, and a final one).
std::int64_t next_snapshot_after(const scenario::Scenario& s, std::int64_t step);

/// Adds one event row to the record of `run_dir` after its monitor has ended
/// (monitor --add-event): carries on the record as a resume does (cut back to
/// the last committed snapshot), appends the row to events.csv and run.sqlite
/// and commits. A folder whose monitor never committed a snapshot gets a fresh
/// record holding this row. Throws std::runtime_error as Recorder does.
void add_event(const scenario::Scenario& s, const std::string& run_dir, const EventRow& e);

}  // namespace swarm::monitor
