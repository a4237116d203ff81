// DIR/sweep.sqlite: table `runs` (one row per finished or failed run: the
// varied keys and the main scenario keys as typed columns, status, the run's
// means, wall_s, its folder) and table `samples` (every metrics.csv row of
// every completed run, with its run_id). Each run goes in within one
// transaction, so a killed sweep leaves no half run.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sweep/sweep.hpp"

struct sqlite3;

namespace swarm::sweep {

/// The main scenario keys recorded in `runs`, with their SQLite types (from the key table).
const std::vector<std::pair<std::string, std::string>>& main_keys();
/// Their values (YAML text) in a resolved scenario (scenario::to_yaml).
std::map<std::string, std::string> main_values(const std::string& scenario_yaml);
/// A column name for a scenario key: dots become underscores.
std::string column_name(const std::string& key);
/// The SQLite type of a varied key: INTEGER when every value is an integer,
/// REAL when every value is a number, else TEXT.
std::string value_type(const std::vector<std::string>& values);

class Store {
 public:
  /// Creates `path` afresh (an old file is replaced).
  Store(const std::string& path, const Sweep& s);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;
  /// One run: `scenario` the cell's main values, `metrics_csv` its metrics.csv
  /// text (empty for a failed run). Throws std::runtime_error.
  void add(int run_id, const Cell& c, const RunResult& r, const std::map<std::string, std::string>& scenario,
           const std::string& metrics_csv);

 private:
  void exec(const std::string& sql);
  void ensure_column(const std::string& table, const std::string& column, const std::string& type);
  sqlite3* db_ = nullptr;
  std::map<std::string, std::map<std::string, std::string>> columns_;  ///< table -> column -> type
};

}  // namespace swarm::sweep
