// The monitor's measures of one run (SPEC.md section 4), from ground truth
// snapshots. Pure: no DDS, no files.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "monitor/core/geometry.hpp"
#include "scenario/scenario.hpp"

namespace swarm::monitor {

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
  std::uint64_t steps[4] = {0, 0, 0, 0};  ///< cumulative forward, turn, reverse, stop
};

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
  double area_lower = 0.0;
  double centroid_x = 0.0;
  double centroid_y = 0.0;
  double beacon_distance = 0.0;
  double axial_ratio = 1.0;
  double forward = 0.0;
  double turn = 0.0;
  double reverse = 0.0;
  double stop = 0.0;
};

/// Column names of metrics.csv, in order.
const std::vector<std::string>& metrics_columns();
/// Values of a row in column order, formatted for CSV.
std::vector<std::string> metrics_values(const MetricsRow& r);

/// Follows connectivity over time and computes rows.
class MetricsTracker {
 public:
  explicit MetricsTracker(const scenario::Scenario& s);

  /// A connectivity check at `step` (every snapshot). Returns the step at which
  /// the run is declared disconnected, once, when this check declares it.
  std::optional<std::int64_t> check(std::int64_t step, const std::vector<RobotSample>& robots);

  /// The full row at `step` (call after check() for the same snapshot).
  MetricsRow row(std::int64_t step, const std::vector<RobotSample>& robots);
  /// Whether the last row had robot-steps to share out (the first row has none).
  bool last_row_has_odometry() const { return last_row_has_odometry_; }

  bool coherent() const { return !declared_; }
  std::optional<std::int64_t> declared_at() const { return declared_at_; }

 private:
  const scenario::Scenario s_;
  bool declared_ = false;
  std::optional<std::int64_t> declared_at_;
  std::optional<std::int64_t> disconnected_since_;
  std::vector<std::uint64_t> last_steps_;  // per robot x 4, at the previous row
  bool last_row_has_odometry_ = false;
};

/// Run means of the rows that count (those before the run was declared disconnected).
struct RunMeans {
  int rows = 0;
  int odometry_rows = 0;  ///< rows with robot-steps since the previous row (not the first)
  double edge_connectivity = 0.0;
  double vertex_connectivity = 0.0;
  double area = 0.0;
  double area_per_robot = 0.0;
  double area_upper = 0.0;
  double area_lower = 0.0;
  double largest = 0.0;
  double components = 0.0;
  double forward = 0.0;
  double turn = 0.0;
  double reverse = 0.0;
  double stop = 0.0;
  double axial_ratio = 0.0;
  double beacon_distance = 0.0;
  void add(const MetricsRow& r, bool has_odometry);
  void finish();
};

}  // namespace swarm::monitor
