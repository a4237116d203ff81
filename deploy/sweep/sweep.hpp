// `swarm sweep`: many real `swarm run`s over a grid of scenario values, and
// their statistics. This header is the pure core (no processes, no files but
// the sweep file itself): the sweep file, its expansion into cells and runs,
// what a finished run folder says, results.csv and cells.csv. The process
// part is runner.cpp, the SQLite record store.cpp.
//
// The sweep file (YAML; every key but one of base/set optional):
//   title: "..."                 # a line for the figures [optional]
//   base: ../scenarios/alpha.yaml  # scenario file, relative to the sweep file (else the working folder)
//   set: {robots: 20, noise: {level: 0.05}}   # inline scenario keys (nested or dotted), or ["k=v", ...]
//   vary: {beta: [1, 2, 5], robots: [20, 60]} # the full grid, the first key varies slowest
//   zip: {cadence: [50, 100], coherence_cadences: [20, 10]}  # values that go together: one more axis
//                                # (or a list of such maps: several axes)
//   seeds: 1-10                  # or [1, 2, 7], or {from: 1, to: 10}
//   steps: 100000                # default: the base scenario's
//   mode: lockstep               # lockstep (default) | realtime
//   measures: [edge_connectivity, area]   # what the figures draw first [optional]
//   windows:                     # per measure, which samples of metrics.csv give the run's value
//     edge_connectivity: last:10 #   [optional; or a list of windows per measure]
//     axial_ratio: second_half   #   whole | last:K | second_half | final | minus_first:K | over_first:K
//   quick: {seeds: 1-2, steps: 5000}      # what --quick runs instead (default: the first 2 seeds,
//                                         # steps at most 5000)
//   slurm:                                # swarm sweep --slurm only [optional]
//     options: [--partition=main, --time=2:00:00]   # given to sbatch (before --slurm-opt's)
//     chunk: 8                            # runs per array task (default 8; --chunk)
//     parallel: 4                         # array tasks at once (default: no limit; --array-parallel)
// Keys in vary/zip are scenario keys (dotted: noise.level); values are YAML
// values, each given to `swarm run --set key=value`. One exception: a key
// `label` (in a zip: the name of each position, e.g. the reading it stands
// for) only names the cells and is a column of the tables; the runs never see it.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace swarm::sweep {

using scenario::ScenarioError;

/// One axis of the grid: one `vary` key, or one `zip` group (several keys
/// whose i-th values go together).
struct Axis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;  ///< values[i][k]: keys[k] at position i (YAML flow text)
  bool zip = false;
};

/// A measurement window: which samples of a run's metrics.csv make its value.
///   whole          the mean of every sample (step 0 included)
///   last:K         the mean of the last K samples
///   second_half    the mean of the samples at or after half the last sample's step
///   final          the last sample
///   minus_first:K  the last sample minus the mean of the first K samples (a change from a baseline)
///   over_first:K   the last sample over the mean of the first K samples (a ratio to a baseline)
struct Window {
  enum class Kind { kWhole, kLast, kSecondHalf, kFinal, kMinusFirst, kOverFirst };
  Kind kind = Kind::kWhole;
  int k = 0;  ///< K of last, minus_first and over_first
};
/// One windowed measure: its column in results.csv and cells.csv is
/// "<measure>_<window>" (edge_connectivity_last10, axial_ratio_second_half).
struct Windowed {
  std::string measure;  ///< a metrics.csv column
  Window window;
  std::string column() const;
  std::string window_text() const;  ///< as written in the sweep file: "last:10"
};
/// "last:10" -> Window. Throws std::invalid_argument naming what is expected.
Window parse_window(const std::string& text);
/// The windowed values of one run from its metrics.csv text (header line,
/// then one row per sample): column -> value; a measure the file lacks, or a
/// window it has too few samples for, is left out. Throws std::runtime_error
/// on a malformed file.
std::map<std::string, double> windowed_values(const std::vector<Windowed>& ws, const std::string& metrics_csv);

struct Sweep {
  std::string file;                     ///< as given (names it in errors)
  std::string title;
  std::optional<std::string> base;      ///< resolved path of the base scenario
  std::vector<std::string> set;         ///< "key=value": the inline keys, then --set
  std::vector<Axis> axes;
  std::vector<uint64_t> seeds;
  std::optional<int64_t> steps;
  std::string mode = "lockstep";
  std::vector<std::string> measures;
  std::vector<Windowed> windows;        ///< the sweep file's windows, in file order
  std::vector<uint64_t> quick_seeds;    ///< empty: the first two seeds
  std::optional<int64_t> quick_steps;   ///< absent: min(steps, 5000)
  bool quick = false;                   ///< apply_quick() was called
  std::vector<std::string> slurm_options;  ///< slurm.options: sbatch options of --slurm
  std::optional<int> slurm_chunk;       ///< slurm.chunk: runs per array task
  std::optional<int> slurm_parallel;    ///< slurm.parallel: array tasks at once
};

/// One point of the grid.
struct Cell {
  int index = 0;
  std::string name;  ///< folder name: "003_beta-2_robots-20"
  std::vector<std::pair<std::string, std::string>> params;  ///< varied key -> value text, in axis order
};

/// Parses sweep file text; `origin` names it in errors; `file_dir` is where a
/// relative base is looked up first. Throws ScenarioError (one line: file, key, value).
Sweep parse(const std::string& yaml_text, const std::string& origin, const std::string& file_dir);
Sweep load(const std::string& path);
/// --quick: the quick seeds and steps.
void apply_quick(Sweep& s);
/// --set for every run: appended after the inline keys. A varied key or one
/// the sweep sets itself (seed, steps, mode) is refused.
void add_sets(Sweep& s, const std::vector<std::string>& sets);

/// Every varied key, in axis order.
std::vector<std::string> varied_keys(const Sweep& s);
/// The grid: the product of the axes, the first axis slowest.
std::vector<Cell> cells(const Sweep& s);
/// `swarm run --set` values of one run: the sweep's sets, the cell's values,
/// then steps, seed and mode.
std::vector<std::string> overrides(const Sweep& s, const Cell& c, uint64_t seed);
/// "runs/<cell>/<seed>": a run's folder inside the sweep folder.
std::string run_rel_dir(const Cell& c, uint64_t seed);

/// The plan as JSON text (DIR/sweep.json): what resume compares and the report reads.
/// `fixed` are scenario values common to every run (for the figures' subtitles).
std::string plan_json(const Sweep& s, const std::map<std::string, std::string>& fixed);
/// The first plan key that differs between two plan_json texts ("" when equal).
std::string plan_mismatch(const std::string& stored_json, const std::string& now_json);

/// What one run folder says.
struct RunResult {
  int cell = 0;
  uint64_t seed = 0;
  std::string status;                     ///< summary.json's status, or "failed"
  bool successful = false, coherent = false;
  std::optional<int64_t> disconnected_at;
  std::map<std::string, double> means;    ///< summary.json's means (less "rows")
  double wall_s = 0.0;
  std::string run_dir;                    ///< relative to the sweep folder
  std::string engine = "processes";       ///< summary.json's engine: processes or inprocess
};

/// A run is finished when its summary.json says completed, for this seed and steps.
bool finished(const std::string& summary_json, uint64_t seed, std::optional<int64_t> steps);
/// summary.json text -> RunResult. Throws std::runtime_error on bad JSON.
RunResult result_from_summary(const std::string& summary_json, int cell, uint64_t seed, const std::string& run_dir);
/// Adds the sweep's windowed values (windowed_values of the run's metrics.csv) to r.means.
void add_windows(const Sweep& s, const std::string& metrics_csv, RunResult& r);
/// A run that did not complete.
RunResult failed_result(int cell, uint64_t seed, const std::string& run_dir, const std::string& status);

/// Sample mean and standard deviation (divides by n - 1; sd absent below 2 values).
struct Moments {
  int n = 0;
  double mean = 0.0;
  std::optional<double> sd;
};
Moments moments(const std::vector<double>& v);

/// The measures of a set of results: every means key (sorted), then wall_s.
std::vector<std::string> measure_names(const std::vector<RunResult>& rs);
/// results.csv: cell, varied keys, seed, status, successful, coherent,
/// disconnected_at, every means key, wall_s, run_dir; rows in plan order.
std::string results_csv(const Sweep& s, const std::vector<Cell>& cs, std::vector<RunResult> rs);
/// cells.csv: cell, varied keys, runs (planned), n (completed), failed,
/// successful (k of n), success_share, then per measure M: M_mean, M_sd (all
/// completed runs), M_mean_successful, M_sd_successful (successful runs only).
std::string cells_csv(const Sweep& s, const std::vector<Cell>& cs, const std::vector<RunResult>& rs);

/// Shortest text that reads back as the same double.
std::string number(double v);
/// A CSV field, quoted when it holds a comma, a quote or a newline.
std::string csv_field(const std::string& v);

}  // namespace swarm::sweep
