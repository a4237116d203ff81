// Writes a run folder's record (README "The run folder"): metrics.csv, poses.csv,
// events.csv, run.sqlite, and the monitor's state file. The output of one
// snapshot is one unit: commit() ends it with the database transaction, the
// CSV flushes, then the state file (written atomically) that records where
// each file ended. A monitor killed at any point and restarted with --resume
// cuts every file back to the last state and carries on, so the record
// neither loses nor repeats a row.
#pragma once

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "monitor/core/database.hpp"
#include "monitor/core/metrics.hpp"
#include "monitor/core/run_state.hpp"

namespace swarm::monitor {

/// The poses.csv header.
const std::string& poses_header();

class Recorder {
 public:
  struct Options {
    std::string dir;
    MeasureSet measures;
    /// Rows of run.sqlite's scenario table (key, value), written once.
    std::vector<std::pair<std::string, std::string>> scenario_rows;
    /// Carry on the record in `dir` if it has a state file (else start afresh).
    bool resume = false;
  };

  /// Fresh: creates (truncating) the CSV files and run.sqlite and removes an old
  /// state file. Resume with a state file: cuts each file back to the state's
  /// marks and appends; restored() holds the state. Throws std::runtime_error
  /// when a file cannot be written, or when the state does not fit the files
  /// (other columns, a file shorter than its mark).
  explicit Recorder(const Options& o);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// The state the record was resumed from (nullopt: a fresh record).
  const std::optional<MonitorState>& restored() const { return restored_; }
  /// metrics.csv's header line.
  const std::string& metrics_header() const { return header_; }

  void event(const EventRow& e);
  /// One metrics row.
  void sample(const MetricsRow& r);
  /// Every robot's pose at `step`, with its component of the delivered graph.
  void poses(std::int64_t step, const std::vector<RobotSample>& robots);
  /// Ends one snapshot's output: commits run.sqlite, flushes the CSV files,
  /// sets `state.marks` to where they end and saves `state` atomically.
  void commit(MonitorState& state);

 private:
  struct File {
    std::FILE* f = nullptr;
    std::uint64_t bytes = 0;  ///< written so far (the file's size once flushed)
  };
  void write(File& file, const std::string& line);

  std::string dir_;
  MeasureSet measures_;
  std::vector<Column> columns_;
  std::string header_;
  std::optional<MonitorState> restored_;
  File metrics_, poses_, events_;
  std::int64_t event_count_ = 0;
  std::unique_ptr<RunDatabase> db_;
};

/// Quotes a CSV field when it needs it.
std::string csv_field(const std::string& s);

}  // namespace swarm::monitor
