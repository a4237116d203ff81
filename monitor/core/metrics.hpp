// The monitor's measures of one run (monitor/README.md "The measures"), from ground truth
// snapshots. Pure: no DDS, no files.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "monitor/core/geometry.hpp"
#include "monitor/core/measures.hpp"
#include "scenario/scenario.hpp"

namespace swarm::monitor {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

/// One robot in a ground-truth snapshot.
struct RobotSample {
  int robot = 0;
  Point position{0.0, 0.0};
  double theta = 0.0;
  bool alive = true;
  int motion = 0;
  int state = 0;
  bool red = false;
  int group = 0;
  int degree = 0;  ///< the robot's own count of neighbours heard in its last round
  bool insider = false;
  bool outsider = false;
  double beta = 0.0;  ///< the robot's own beta in force, as it reports it
  std::uint64_t steps[4] = {0, 0, 0, 0};  ///< cumulative forward, turn, reverse, stop
  /// Senders the radio delivered to this robot in the last round (world's
  /// RobotTruth.heard: cadence + readings.clock_perturbation_steps steps), ascending.
  std::vector<int> heard;
};

/// The delivered graph: over the alive robots (vertex k is the k-th alive robot
/// of `robots`), an edge between two robots when the radio delivered a message
/// between them, either way, in the last round (RobotSample::heard).
CommGraph delivered_graph(const std::vector<RobotSample>& robots);
/// Each robot's component in the delivered graph (0.. in order of the lowest
/// robot of each), -1 for a dead robot.
std::vector<int> delivered_components(const std::vector<RobotSample>& robots);

/// One row of events.csv.
struct EventRow {
  std::int64_t step = 0;
  std::string kind;
  int robot = -1;  ///< -1 when not about one robot
  std::string detail;
};

/// The optional measures a run records, decided once from its scenario, so that
/// the columns of metrics.csv are fixed for the whole run.
struct MeasureSet {
  bool taxis = false;         ///< progress toward the beacon
  int groups = 0;             ///< group measures for groups 0..groups-1; 0: none
  bool localisation = false;  ///< insiders' and outsiders' share and distance
  /// The whole swarm's distance to its centroid, the reference of both the
  /// group and the localisation measures (thesis ch. 4.5.2, 6.1.2).
  bool swarm_spread() const { return groups > 0 || localisation; }
  bool operator==(const MeasureSet&) const = default;
};

/// The groups of the group algorithms: robot id mod 3 (thesis ch. 6.1.2). A
/// two-group concentric run still has at most three labels, so three are kept;
/// a label no robot carries gives empty columns.
inline constexpr int kGroupCount = 3;

/// taxis: the beacon is on, or the algorithm is taxis or axis; groups: concentric
/// and radial; localisation: localisation.
MeasureSet measures_for(const scenario::Scenario& s);

/// One column of metrics.csv.
struct Column {
  std::string name;
  bool integer = false;              ///< integer (or 0/1) values; else real
  const Measure* measure = nullptr;  ///< its row of measure_table()
  std::size_t index = 0;             ///< the group, or g * groups + h, of a per-group or per-pair measure
};

/// The columns of metrics.csv, in the order of measure_table(), those of the run's
/// MeasureSet: the 21 base columns (monitor/README.md "metrics.csv columns"), then the
/// optional ones of `m` (see README "The run folder"), then the delivered graph's
/// delivered_components and delivered_edge_connectivity.
std::vector<Column> metrics_columns(const MeasureSet& m);

/// One row of metrics.csv.
struct MetricsRow {
  std::int64_t step = 0;
  int robots = 0;
  int alive = 0;
  int components = 0;
  int largest = 0;
  bool connected = false;
  bool coherent = true;
  int edge_connectivity = 0;
  int vertex_connectivity = 0;
  double area = 0.0;
  double area_per_robot = 0.0;
  double area_upper = 0.0;
  double area_packed = 0.0;
  double centroid_x = 0.0;
  double centroid_y = 0.0;
  double beacon_distance = 0.0;
  double axial_ratio = 1.0;
  double forward = 0.0;
  double turn = 0.0;
  double reverse = 0.0;
  double stop = 0.0;
  /// The delivered graph's components and edge connectivity (delivered_graph()):
  /// what the radio carried, beside the range graph's `components` and `edge_connectivity`.
  int delivered_components = 0;
  int delivered_edge_connectivity = 0;
  // Optional measures (MeasureSet); kNoValue where a value does not exist
  // (an empty group, no insider). Distances in units.
  double progress = kNoValue;  ///< centroid_y minus its value at the first row
  double swarm_distance = kNoValue;  ///< mean distance of the alive robots to their centroid
  double swarm_distance_sd = kNoValue;
  std::vector<double> group_distance;     ///< per group: mean distance to the swarm's centroid
  std::vector<double> group_distance_sd;  ///< per group: its standard deviation
  /// mindist[g * groups + h]: mean over robots of g of the distance to the
  /// nearest robot of h (g != h; the diagonal stays kNoValue).
  std::vector<double> mindist;
  std::vector<double> mindist_baseline;  ///< mindist at the first row where it exists
  double insider_share = kNoValue;       ///< insiders / alive robots
  double outsider_share = kNoValue;
  double insider_distance = kNoValue;    ///< insiders' mean distance to the swarm's centroid
  double insider_distance_sd = kNoValue;
  double outsider_distance = kNoValue;
  double outsider_distance_sd = kNoValue;
};

/// Values of a row in column order as numbers (integers exact); NaN = no value.
std::vector<double> metrics_numbers(const MetricsRow& r, const MeasureSet& m);
/// A value as metrics.csv writes it: integers plainly, reals with 6 significant
/// digits, no value as an empty field.
std::string format_metric(double v, bool integer);
/// Values of a row in column order, formatted for CSV.
std::vector<std::string> metrics_values(const MetricsRow& r, const MeasureSet& m);

/// Everything a MetricsTracker remembers between snapshots; saved after every
/// snapshot so that a restarted monitor carries on exactly (monitor --resume).
struct TrackerState {
  bool declared = false;
  std::optional<std::int64_t> declared_at;
  std::optional<std::int64_t> disconnected_since;
  std::vector<std::uint64_t> last_steps;  ///< per robot x 4, at the previous row
  bool last_row_has_odometry = false;
  double start_centroid_y = kNoValue;     ///< progress baseline, from the first row
  std::vector<double> mindist_baseline;   ///< groups x groups, kNoValue until known
  bool operator==(const TrackerState&) const;
};

/// Follows connectivity over time and computes rows.
class MetricsTracker {
 public:
  /// A fresh tracker, or one that carries on from `restored`.
  explicit MetricsTracker(const scenario::Scenario& s, TrackerState restored = {});

  /// A connectivity check at `step` (every snapshot). Returns the step at which
  /// the run is declared disconnected, once, when this check declares it.
  std::optional<std::int64_t> check(std::int64_t step, const std::vector<RobotSample>& robots);

  /// The full row at `step` (call after check() for the same snapshot).
  MetricsRow row(std::int64_t step, const std::vector<RobotSample>& robots);
  /// Whether the last row had robot-steps to share out (the first row has none).
  bool last_row_has_odometry() const { return st_.last_row_has_odometry; }

  bool coherent() const { return !st_.declared; }
  std::optional<std::int64_t> declared_at() const { return st_.declared_at; }
  const MeasureSet& measures() const { return m_; }
  const TrackerState& state() const { return st_; }

 private:
  std::vector<std::pair<double, double>> bound_cache_;  // a(k), l(k) by degree k
  void optional_measures(MetricsRow& r, const std::vector<RobotSample>& robots, const Point& c);

  const scenario::Scenario s_;
  const MeasureSet m_;
  TrackerState st_;
};

/// Run means of the rows that count (those before the run was declared
/// disconnected), each measure as measure_table() says (Measure::mean). Holds
/// running sums until finish().
struct RunMeans {
  int rows = 0;
  int odometry_rows = 0;  ///< rows with robot-steps since the previous row (not the first)
  /// The measures averaged over every row or over the odometry rows (Mean::kEveryRow,
  /// Mean::kOdometryRows), by name: every one of them, from 0.
  std::map<std::string, double> value = zero_sums();
  /// The measures averaged over the rows where they have a value (Mean::kRowsWithValue),
  /// the run's columns of them in order: name, sum and count.
  std::vector<std::string> extra_names;
  std::vector<double> extra_sum;
  std::vector<int> extra_count;
  void add(const MetricsRow& r, bool has_odometry, const MeasureSet& m);
  /// Turns sums into means (an extra column without values: NaN).
  void finish();
  static std::map<std::string, double> zero_sums();
};

}  // namespace swarm::monitor
