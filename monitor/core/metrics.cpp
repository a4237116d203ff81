#include "monitor/core/metrics.hpp"

#include <cmath>
#include <cstdio>

namespace swarm::monitor {
namespace {

std::string fmt_double(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

const std::vector<std::string>& metrics_columns() {
  static const std::vector<std::string> cols = {
      "step", "robots", "alive", "components", "largest", "connected", "coherent",
      "edge_connectivity", "vertex_connectivity", "area", "area_per_robot", "area_upper",
      "area_lower", "centroid_x", "centroid_y", "beacon_distance", "axial_ratio", "forward",
      "turn", "reverse", "stop"};
  return cols;
}

std::vector<std::string> metrics_values(const MetricsRow& r) {
  return {std::to_string(r.step), std::to_string(r.robots), std::to_string(r.alive),
          std::to_string(r.components), std::to_string(r.largest), r.connected ? "1" : "0",
          r.coherent ? "1" : "0", std::to_string(r.edge_connectivity),
          std::to_string(r.vertex_connectivity), fmt_double(r.area), fmt_double(r.area_per_robot),
          fmt_double(r.area_upper), fmt_double(r.area_lower), fmt_double(r.centroid_x),
          fmt_double(r.centroid_y), fmt_double(r.beacon_distance), fmt_double(r.axial_ratio),
          fmt_double(r.forward), fmt_double(r.turn), fmt_double(r.reverse), fmt_double(r.stop)};
}

MetricsTracker::MetricsTracker(const scenario::Scenario& s) : s_(s) {}

namespace {
std::vector<Point> alive_positions(const std::vector<RobotSample>& robots) {
  std::vector<Point> pts;
  for (const auto& r : robots) {
    if (r.alive) pts.push_back(r.position);
  }
  return pts;
}
}  // namespace

std::optional<std::int64_t> MetricsTracker::check(std::int64_t step, const std::vector<RobotSample>& robots) {
  if (declared_) return std::nullopt;
  const auto pts = alive_positions(robots);
  const CommGraph g(pts, s_.comm_range);
  const bool connected = connected_components(g).count <= 1;
  if (connected) {
    disconnected_since_.reset();
    return std::nullopt;
  }
  if (!disconnected_since_) disconnected_since_ = step;
  // Disconnected for longer than the coherence constant: the swarm has split for good.
  if (step - *disconnected_since_ > s_.coherence_steps()) {
    declared_ = true;
    declared_at_ = step;
    return step;
  }
  return std::nullopt;
}

MetricsRow MetricsTracker::row(std::int64_t step, const std::vector<RobotSample>& robots) {
  MetricsRow r;
  r.step = step;
  r.robots = static_cast<int>(robots.size());
  const auto pts = alive_positions(robots);
  r.alive = static_cast<int>(pts.size());
  const CommGraph g(pts, s_.comm_range);
  const auto comps = connected_components(g);
  r.components = comps.count;
  r.largest = static_cast<int>(comps.largest.size());
  r.connected = comps.count == 1;
  r.coherent = !declared_;
  r.edge_connectivity = edge_connectivity(g);
  r.vertex_connectivity = vertex_connectivity(g);
  std::vector<Point> largest;
  for (int v : comps.largest) largest.push_back(pts[static_cast<std::size_t>(v)]);
  r.area = union_area(largest, s_.comm_range);
  r.area_per_robot = largest.empty() ? 0.0 : r.area / static_cast<double>(largest.size());
  for (int v = 0; v < g.size(); ++v) {
    r.area_upper += area_upper_contribution(g.degree(v), s_.comm_range);
    r.area_lower += area_lower_contribution(g.degree(v), s_.comm_range, s_.ir_range);
  }
  const Point c = centroid(pts);
  r.centroid_x = c.x();
  r.centroid_y = c.y();
  r.beacon_distance = (c - Point{s_.beacon.x, s_.beacon.y}).norm();
  r.axial_ratio = axial_ratio(pts);

  // Odometry shares over the robot-steps since the previous row.
  if (last_steps_.size() != robots.size() * 4) last_steps_.assign(robots.size() * 4, 0);
  double d[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < robots.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      const auto now = robots[i].steps[k];
      auto& prev = last_steps_[i * 4 + static_cast<std::size_t>(k)];
      d[k] += static_cast<double>(now - prev);
      prev = now;
    }
  }
  const double total = d[0] + d[1] + d[2] + d[3];
  last_row_has_odometry_ = total > 0;
  if (total > 0) {
    r.forward = d[0] / total;
    r.turn = d[1] / total;
    r.reverse = d[2] / total;
    r.stop = d[3] / total;
  }
  return r;
}

void RunMeans::add(const MetricsRow& r, bool has_odometry) {
  ++rows;
  edge_connectivity += r.edge_connectivity;
  vertex_connectivity += r.vertex_connectivity;
  area += r.area;
  area_per_robot += r.area_per_robot;
  area_upper += r.area_upper;
  area_lower += r.area_lower;
  largest += r.largest;
  components += r.components;
  if (has_odometry) {
    ++odometry_rows;
    forward += r.forward;
    turn += r.turn;
    reverse += r.reverse;
    stop += r.stop;
  }
  axial_ratio += r.axial_ratio;
  beacon_distance += r.beacon_distance;
}

void RunMeans::finish() {
  if (rows == 0) return;
  const double n = rows;
  for (double* v : {&edge_connectivity, &vertex_connectivity, &area, &area_per_robot, &area_upper,
                    &area_lower, &largest, &components, &axial_ratio, &beacon_distance}) {
    *v /= n;
  }
  if (odometry_rows > 0) {
    for (double* v : {&forward, &turn, &reverse, &stop}) *v /= odometry_rows;
  }
}

}  // namespace swarm::monitor
