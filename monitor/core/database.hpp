// RUN_DIR/run.sqlite: the run's record as one SQLite database, beside the CSV
// files and written in the same step (one transaction per snapshot).
//
// Tables:
//   scenario(key TEXT PRIMARY KEY, value TEXT)   'yaml' holds the resolved
//            scenario; also run_id, robots, steps, seed, mode, algorithm,
//            sample_interval, check_interval, comm_range, columns
//   samples(step INTEGER PRIMARY KEY, <one column per metrics.csv column>)
//            integers as INTEGER, reals as REAL, no value as NULL
//   poses(step, robot, x, y, theta, state, red, "group", insider, outsider,
//         degree, alive, beta, delivered_component, PRIMARY KEY (step, robot))
//   events(seq INTEGER PRIMARY KEY, step, kind, robot, detail)  seq: the
//            event's row number in events.csv, from 0
// Writes replace rows with the same key, so replaying a snapshot is harmless.
#pragma once

#include <sqlite3.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "monitor/core/metrics.hpp"

namespace swarm::monitor {

class RunDatabase {
 public:
  /// Opens `path`, creating it and its tables if needed (WAL journal, so that
  /// readers never block the monitor). Throws std::runtime_error, also when an
  /// existing samples table has other columns than `columns`.
  RunDatabase(const std::string& path, const std::vector<Column>& columns);
  RunDatabase(const RunDatabase&) = delete;
  RunDatabase& operator=(const RunDatabase&) = delete;
  ~RunDatabase();

  /// Sets scenario rows (replacing rows with the same key).
  void put_scenario(const std::vector<std::pair<std::string, std::string>>& rows);
  /// Drops what lies beyond a committed cut of the record: samples after
  /// `last_row_step`, poses after `last_pose_step`, events from `events` on.
  void truncate_after(std::int64_t last_row_step, std::int64_t last_pose_step, std::int64_t events);

  /// Opens a transaction unless one is open.
  void begin();
  /// Commits the open transaction, if any.
  void commit();
  /// One metrics row, values in column order (NaN: NULL).
  void sample(const std::vector<double>& values);
  /// Every robot's pose at `step`; `delivered`: its delivered_component, per robot.
  void poses(std::int64_t step, const std::vector<RobotSample>& robots, const std::vector<int>& delivered);
  void event(std::int64_t seq, const EventRow& e);

 private:
  struct DbDeleter {
    void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
  };
  struct StmtDeleter {
    void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
  };
  using Stmt = std::unique_ptr<sqlite3_stmt, StmtDeleter>;
  void exec(const std::string& sql);
  Stmt prepare(const std::string& sql);
  void step(sqlite3_stmt* s, const char* what);
  [[noreturn]] void fail(const std::string& what) const;

  std::string path_;
  // Declared before the statements, so destroyed after them.
  std::unique_ptr<sqlite3, DbDeleter> db_;
  std::vector<Column> columns_;
  bool in_transaction_ = false;
  Stmt insert_sample_, insert_pose_, insert_event_, put_scenario_;
};

}  // namespace swarm::monitor
