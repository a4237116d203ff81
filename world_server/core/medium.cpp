// The radio medium and the robots' sensors, as pure geometry.
#include "world_server/core/medium.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/numbers.hpp"

namespace swarm::world {

// ---------------------------------------------------------------- SpatialGrid

SpatialGrid::SpatialGrid(std::span<const Point> points, double cell_size)
    : points_(points), cell_(cell_size), inv_lookup_(0.0) {
  if (!std::isfinite(cell_size) || !(cell_size > 0.0)) {
    throw std::invalid_argument("SpatialGrid: cell size must be finite and > 0, got " +
                                std::to_string(cell_size));
  }
  inv_lookup_ = 1.0 / (cell_size * (1.0 + kCellSlack));
  const std::size_t n = points.size();
  if (n == 0) {
    dense_ = true;  // empty box: every lookup misses
    start_.assign(1, 0);
    return;
  }
  std::vector<std::int64_t> cxs(n);
  std::vector<std::int64_t> cys(n);
  std::int64_t x_lo = kMaxCell, x_hi = -kMaxCell, y_lo = kMaxCell, y_hi = -kMaxCell;
  for (std::size_t j = 0; j < n; ++j) {
    cxs[j] = cell_coord(points[j].x());
    cys[j] = cell_coord(points[j].y());
    x_lo = std::min(x_lo, cxs[j]);
    x_hi = std::max(x_hi, cxs[j]);
    y_lo = std::min(y_lo, cys[j]);
    y_hi = std::max(y_hi, cys[j]);
  }
  const std::int64_t w = x_hi - x_lo + 1;
  const std::int64_t h = y_hi - y_lo + 1;
  order_.resize(n);
  if (w * h <= 4 * static_cast<std::int64_t>(n) + 64) {
    // Dense: counting sort by cell, stable, so each run is index-ascending.
    dense_ = true;
    cx0_ = x_lo;
    cy0_ = y_lo;
    w_ = w;
    h_ = h;
    std::vector<std::size_t> cell_of(n);
    start_.assign(static_cast<std::size_t>(w * h) + 1, 0);
    for (std::size_t j = 0; j < n; ++j) {
      cell_of[j] = static_cast<std::size_t>((cys[j] - y_lo) * w + (cxs[j] - x_lo));
      ++start_[cell_of[j] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t j = 0; j < n; ++j) {
      order_[static_cast<std::size_t>(fill[cell_of[j]]++)] = static_cast<int>(j);
    }
    return;
  }
  // Sparse: sort by (cell key, index).
  std::vector<std::pair<std::uint64_t, int>> entries;
  entries.reserve(n);
  for (std::size_t j = 0; j < n; ++j) entries.emplace_back(key_of(cxs[j], cys[j]), static_cast<int>(j));
  std::sort(entries.begin(), entries.end());
  keys_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    keys_[k] = entries[k].first;
    order_[k] = entries[k].second;
  }
}

std::vector<int> SpatialGrid::collect_wide(const Point& q, double radius, int skip) const {
  std::vector<int> out;
  const double r2 = radius * radius;
  const double n = static_cast<double>(points_.size());
  const double kd = std::ceil(radius * inv_lookup_) + 1.0;
  if (!std::isfinite(kd) || (2.0 * kd + 1.0) * (2.0 * kd + 1.0) >= n) {
    // The window covers more cells than there are points: plain scan.
    for (std::size_t j = 0; j < points_.size(); ++j) {
      const int ji = static_cast<int>(j);
      if (ji != skip && (points_[j] - q).squaredNorm() <= r2) out.push_back(ji);
    }
    return out;  // already ascending
  }
  const auto k = static_cast<std::int64_t>(kd);
  const std::int64_t cx = cell_coord(q.x());
  const std::int64_t cy = cell_coord(q.y());
  for (std::int64_t x = cx - k; x <= cx + k; ++x) {
    for (std::int64_t y = cy - k; y <= cy + k; ++y) {
      const auto [b, e] = cell_run(x, y);
      for (int t = b; t < e; ++t) {
        const int j = order_[static_cast<std::size_t>(t)];
        if (j != skip && (points_[static_cast<std::size_t>(j)] - q).squaredNorm() <= r2) {
          out.push_back(j);
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> SpatialGrid::within(int i, double radius) const {
  if (i < 0 || static_cast<std::size_t>(i) >= points_.size()) {
    throw std::out_of_range("SpatialGrid::within: index " + std::to_string(i) +
                            " out of range (size " + std::to_string(points_.size()) + ")");
  }
  std::vector<int> out;
  for_each_within(i, radius, [&out](int j) { out.push_back(j); });
  return out;
}

std::vector<int> SpatialGrid::within_point(const Point& q, double radius) const {
  std::vector<int> out;
  auto push = [&out](int j) { out.push_back(j); };
  visit(q, radius, -1, push);
  return out;
}

// ---------------------------------------------------------------- radio

std::vector<int> radio_receivers(const SpatialGrid& grid, std::span<const Point> positions,
                                 std::span<const std::uint8_t> alive, int sender, double range,
                                 double loss, std::mt19937_64& rng, scenario::MessageLoss mode) {
  if (grid.size() != positions.size() || alive.size() != positions.size()) {
    throw std::invalid_argument("radio_receivers: grid, positions and alive sizes differ");
  }
  if (sender < 0 || static_cast<std::size_t>(sender) >= positions.size()) {
    throw std::invalid_argument("radio_receivers: bad sender id " + std::to_string(sender));
  }
  std::vector<int> out;
  if (alive[static_cast<std::size_t>(sender)] == 0) return out;
  const bool lossy = loss > 0.0;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const bool per_broadcast = mode == scenario::MessageLoss::kPerBroadcast;
  if (per_broadcast && lossy && uni(rng) < loss) return out;  // the whole message is lost
  grid.for_each_within(sender, range, [&](int j) {
    if (alive[static_cast<std::size_t>(j)] == 0) return;
    if (!per_broadcast && lossy && uni(rng) < loss) return;  // dropped
    out.push_back(j);
  });
  return out;
}

// ---------------------------------------------------------------- geometry helpers

namespace {

double cross(const Point& a, const Point& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Bearing of direction d relative to heading theta, wrapped to (-pi, pi].
double relative_bearing(const Point& d, double theta) {
  double b = std::remainder(std::atan2(d.y(), d.x()) - theta, 2.0 * kPi);  // [-pi, pi]
  if (b <= -kPi) b += 2.0 * kPi;
  return b;
}

void mark_sector(IrReading& r, double b) {
  if (b >= 0.0 && b <= kPi / 2.0) r.front_left = true;
  if (b < 0.0 && b >= -kPi / 2.0) r.front_right = true;
  if (std::abs(b) > 3.0 * kPi / 4.0) r.back = true;
}

void mark_all(IrReading& r) { r.front_left = r.front_right = r.back = true; }

/// Closest point to p on segment [a, b].
Point closest_on_segment(const Point& p, const Point& a, const Point& b) {
  const Point ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return a;
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

double segment_point_distance2(const Point& a, const Point& b, const Point& p) {
  return (closest_on_segment(p, a, b) - p).squaredNorm();
}

/// +1 for a counter-clockwise polygon, -1 for clockwise, 0 when degenerate
/// (fewer than 3 vertices or zero area: treated as a polyline without interior).
double orientation(const std::vector<Point>& v) {
  if (v.size() < 3) return 0.0;
  double area2 = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) area2 += cross(v[k], v[(k + 1) % v.size()]);
  if (area2 > 0.0) return 1.0;
  if (area2 < 0.0) return -1.0;
  return 0.0;
}

/// Point in (or on) a convex polygon with orientation s != 0.
bool inside_convex(const std::vector<Point>& v, double s, const Point& p) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Point& a = v[k];
    const Point& b = v[(k + 1) % v.size()];
    if (s * cross(b - a, p - a) < 0.0) return false;
  }
  return true;
}

/// Closest point of the polygon's boundary (or polyline, or single vertex) to p.
Point closest_on_boundary(const std::vector<Point>& v, const Point& p) {
  if (v.size() == 1) return v[0];
  Point best = v[0];
  double best_d2 = (v[0] - p).squaredNorm();
  const std::size_t edges = v.size() == 2 ? 1 : v.size();
  for (std::size_t k = 0; k < edges; ++k) {
    const Point c = closest_on_segment(p, v[k], v[(k + 1) % v.size()]);
    const double d2 = (c - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = c;
    }
  }
  return best;
}

int sign(double x) { return (x > 0.0) - (x < 0.0); }

bool on_segment_collinear(const Point& a, const Point& b, const Point& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

/// Closed segments [p1, p2] and [q1, q2] share a point.
bool segments_intersect(const Point& p1, const Point& p2, const Point& q1, const Point& q2) {
  const int d1 = sign(cross(q2 - q1, p1 - q1));
  const int d2 = sign(cross(q2 - q1, p2 - q1));
  const int d3 = sign(cross(p2 - p1, q1 - p1));
  const int d4 = sign(cross(p2 - p1, q2 - p1));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && on_segment_collinear(q1, q2, p1)) return true;
  if (d2 == 0 && on_segment_collinear(q1, q2, p2)) return true;
  if (d3 == 0 && on_segment_collinear(p1, p2, q1)) return true;
  if (d4 == 0 && on_segment_collinear(p1, p2, q2)) return true;
  return false;
}

/// Closed segment [p0, p1] meets the closed polygon (boundary or interior).
bool segment_hits_polygon(const std::vector<Point>& v, const Point& p0, const Point& p1) {
  if (v.empty()) return false;
  const double s = orientation(v);
  if (s == 0.0) {
    // Degenerate: a point or a polyline.
    if (v.size() == 1) return segment_point_distance2(p0, p1, v[0]) <= 0.0;
    for (std::size_t k = 0; k + 1 < v.size(); ++k) {
      if (segments_intersect(p0, p1, v[k], v[k + 1])) return true;
    }
    return false;
  }
  // Cyrus-Beck clipping of p(t) = p0 + t d, t in [0, 1], against the convex polygon.
  const Point d = p1 - p0;
  double t_lo = 0.0;
  double t_hi = 1.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Point& a = v[k];
    const Point e = v[(k + 1) % v.size()] - a;
    const double num = s * cross(e, p0 - a);  // >= 0: p0 inside this edge's half-plane
    const double den = s * cross(e, d);
    if (den == 0.0) {
      if (num < 0.0) return false;  // parallel and outside
      continue;
    }
    const double t = -num / den;
    if (den > 0.0) {
      t_lo = std::max(t_lo, t);
    } else {
      t_hi = std::min(t_hi, t);
    }
    if (t_lo > t_hi) return false;
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------- IR

IrReading sense_ir(int i, std::span<const Pose> poses, const SpatialGrid& grid, double ir_range,
                   double body_radius, std::span<const scenario::Obstacle> obstacles) {
  if (i < 0 || static_cast<std::size_t>(i) >= poses.size() || grid.size() != poses.size()) {
    throw std::invalid_argument("sense_ir: bad robot id or grid/poses size mismatch");
  }
  IrReading r;
  const Pose& me = poses[static_cast<std::size_t>(i)];
  const Point& c = me.position;
  grid.for_each_within(i, ir_range, [&](int j) {
    const Point d = poses[static_cast<std::size_t>(j)].position - c;
    if (d.x() == 0.0 && d.y() == 0.0) {
      mark_all(r);
    } else {
      mark_sector(r, relative_bearing(d, me.theta));
    }
  });
  const double reach = ir_range - body_radius;
  for (const scenario::Obstacle& ob : obstacles) {
    if (ob.kind == scenario::Obstacle::Kind::kDisc) {
      const Point d = ob.centre - c;
      const double dist_centre = d.norm();
      if (dist_centre <= ob.radius) {
        mark_all(r);
      } else if (dist_centre - ob.radius <= reach) {
        mark_sector(r, relative_bearing(d, me.theta));
      }
    } else {
      const std::vector<Point>& v = ob.vertices;
      if (v.empty()) continue;
      const double s = orientation(v);
      if (s != 0.0 && inside_convex(v, s, c)) {
        mark_all(r);
        continue;
      }
      const Point d = closest_on_boundary(v, c) - c;
      const double dist = d.norm();
      if (dist <= 0.0) {
        mark_all(r);
      } else if (dist <= reach) {
        mark_sector(r, relative_bearing(d, me.theta));
      }
    }
  }
  return r;
}

// ---------------------------------------------------------------- light

bool sense_light(int i, std::span<const Pose> poses, double body_radius, const Point& beacon,
                 std::span<const scenario::Obstacle> obstacles) {
  if (i < 0 || static_cast<std::size_t>(i) >= poses.size()) {
    throw std::invalid_argument("sense_light: bad robot id " + std::to_string(i));
  }
  const Point& c = poses[static_cast<std::size_t>(i)].position;
  const double br2 = body_radius * body_radius;
  for (std::size_t j = 0; j < poses.size(); ++j) {
    if (static_cast<int>(j) == i) continue;
    if (segment_point_distance2(c, beacon, poses[j].position) <= br2) return false;
  }
  for (const scenario::Obstacle& ob : obstacles) {
    if (ob.kind == scenario::Obstacle::Kind::kDisc) {
      if (segment_point_distance2(c, beacon, ob.centre) <= ob.radius * ob.radius) return false;
    } else if (segment_hits_polygon(ob.vertices, c, beacon)) {
      return false;
    }
  }
  return true;
}

}  // namespace swarm::world
