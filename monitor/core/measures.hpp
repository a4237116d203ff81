// The one table of the monitor's measures (monitor/README.md "The measures"): every
// column of metrics.csv with its type, when a run has it, how summary.json's means
// count it, its unit and its words. The columns, a row's numbers and text, the
// database's columns, the run means, swarm_watch's line and the description the
// reports and the view read (`monitor --measures-json`, measures.json) all come
// from it. Pure: no DDS, no files.
//
// A new measure: a field of MetricsRow (metrics.hpp), its row in kMeasures
// (measures.cpp) and its computation (metrics.cpp or geometry.cpp).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace swarm::monitor {

struct MetricsRow;

/// When a run has a measure's columns (MeasureSet, measures_for()).
enum class When {
  kAlways,
  kTaxis,         ///< beacon on, or taxis / axis
  kSpread,        ///< the group or the localisation measures' reference
  kPerGroup,      ///< one column per group g (the name's {g})
  kPerPair,       ///< one column per ordered pair g != h (the name's {g}, {h})
  kLocalisation,
};

/// What summary.json's `means` (and monitor.state's sums) hold of a measure.
enum class Mean {
  kNone,           ///< not averaged
  kEveryRow,       ///< over every counted row
  kOdometryRows,   ///< over the counted rows with robot-steps since the previous one (not the first)
  kRowsWithValue,  ///< over the counted rows where it has a value
};

/// One measure: one column of metrics.csv, or a family of them (kPerGroup, kPerPair).
struct Measure {
  const char* name;   ///< column name; {g} and {h} stand for group numbers
  bool integer;       ///< integer (or 0/1) values, written plainly; else real, 6 significant digits
  When when;
  Mean mean;
  const char* unit;   ///< step, robots, count, links, flag, units, units², ratio, share
  bool can_be_negative;
  const char* label;  ///< in words, without the unit
  /// swarm_watch: the value's printf format on the line, nullptr when not shown
  /// (or, for step, alive, components and coherent, shown by watch_line() itself).
  const char* watch_format;
  const char* watch_word;  ///< the word before it; nullptr: the column's name
  /// The value in a row; `index` is the group (kPerGroup) or g * groups + h (kPerPair).
  double (*value)(const MetricsRow& r, std::size_t index);
};

/// Every measure, in the order of metrics.csv's columns.
const std::vector<Measure>& measure_table();
/// The measure a column of metrics.csv belongs to (group numbers 0..9), or nullptr.
const Measure* measure_of(const std::string& column);
/// The table as JSON (`monitor --measures-json`, measures.json beside the binaries):
/// {"version": 1, "measures": [{name, pattern, integer, when, mean, unit, can_be_negative,
/// label}, ...]}, `pattern` a regular expression over the column names.
std::string measures_json();

}  // namespace swarm::monitor
