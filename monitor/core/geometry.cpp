// Pure geometry and graph measures of a swarm (monitor/README.md "The measures").
#include "monitor/core/geometry.hpp"

#include "common/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace swarm::monitor {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// ---------------------------------------------------------------------------
// Union area helpers

/// Adds the Green's-theorem term 0.5 * \oint (x dy - y dx) of the arc [t1,t2]
/// of the circle (c, r).
double arc_term(const Point& c, double r, double t1, double t2) {
  return 0.5 * (r * r * (t2 - t1) + c.x() * r * (std::sin(t2) - std::sin(t1)) -
                c.y() * r * (std::cos(t2) - std::cos(t1)));
}

// ---------------------------------------------------------------------------
// Pairs of nearby points

/// Calls f(a, b) once for every pair a < b of points in the same or adjacent
/// cells of a square grid of side just over `reach`: every pair within reach,
/// and some beyond it (the caller decides). All pairs when the grid would not
/// be exact (non-positive reach, non-finite or huge coordinates).
template <class F>
void for_near_pairs(std::span<const Point> pts, double reach, F&& f) {
  const int n = static_cast<int>(pts.size());
  const double side = reach * (1.0 + 1e-6);  // a rounding margin
  bool gridded = reach > 0.0 && std::isfinite(side);
  for (const Point& p : pts) gridded = gridded && std::abs(p.x()) < 1e12 * side && std::abs(p.y()) < 1e12 * side;
  if (!gridded) {
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) f(a, b);
    return;
  }
  struct Cell {
    std::int64_t x, y;
    int point;
    bool operator<(const Cell& o) const { return std::tie(x, y, point) < std::tie(o.x, o.y, o.point); }
  };
  std::vector<Cell> cells(pts.size());
  for (int i = 0; i < n; ++i) {
    cells[i] = {static_cast<std::int64_t>(std::floor(pts[i].x() / side)),
                static_cast<std::int64_t>(std::floor(pts[i].y() / side)), i};
  }
  std::vector<Cell> sorted = cells;
  std::sort(sorted.begin(), sorted.end());
  for (const Cell& c : cells) {
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      // Cells (x+dx, y-1) .. (x+dx, y+1) are one run of the sorted list.
      auto it = std::lower_bound(sorted.begin(), sorted.end(), Cell{c.x + dx, c.y - 1, -1});
      for (; it != sorted.end() && it->x == c.x + dx && it->y <= c.y + 1; ++it) {
        if (c.point < it->point) f(c.point, it->point);
      }
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// CommGraph

CommGraph::CommGraph(std::span<const Point> points, double range)
    : adjacency_(points.size()) {
  const double range_sq = range * range;
  for_near_pairs(points, range, [&](int a, int b) {
    if ((points[a] - points[b]).squaredNorm() <= range_sq) {
      adjacency_[a].push_back(b);
      adjacency_[b].push_back(a);
    }
  });
  for (auto& list : adjacency_) std::sort(list.begin(), list.end());
}

CommGraph::CommGraph(int n, const std::vector<std::pair<int, int>>& edges)
    : adjacency_(static_cast<std::size_t>(std::max(n, 0))) {
  for (const auto& [a, b] : edges) {
    if (a < 0 || b < 0 || a >= n || b >= n) {
      throw std::invalid_argument("CommGraph: edge endpoint out of range");
    }
    if (a == b) continue;  // self-loops carry no connectivity information
    adjacency_[a].push_back(b);
    adjacency_[b].push_back(a);
  }
  for (auto& list : adjacency_) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
}

int CommGraph::edge_count() const {
  std::size_t sum = 0;
  for (const auto& list : adjacency_) sum += list.size();
  return static_cast<int>(sum / 2);
}

bool CommGraph::adjacent(int a, int b) const {
  if (a < 0 || b < 0 || a >= size() || b >= size()) return false;
  const auto& list = adjacency_[a];
  return std::binary_search(list.begin(), list.end(), b);
}

// ---------------------------------------------------------------------------
// Connectivity

Components connected_components(const CommGraph& g) {
  const int n = g.size();
  Components result;
  result.label.assign(static_cast<std::size_t>(n), -1);
  std::vector<int> sizes;
  std::vector<int> stack;
  for (int start = 0; start < n; ++start) {
    if (result.label[start] >= 0) continue;
    const int label = result.count++;
    int size = 0;
    result.label[start] = label;
    stack.push_back(start);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      ++size;
      for (int w : g.neighbours(v)) {
        if (result.label[w] < 0) {
          result.label[w] = label;
          stack.push_back(w);
        }
      }
    }
    sizes.push_back(size);
  }
  if (result.count > 0) {
    // max_element returns the first maximum, i.e. the lowest label on ties.
    const int best = static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    result.largest.reserve(static_cast<std::size_t>(sizes[best]));
    for (int v = 0; v < n; ++v) {
      if (result.label[v] == best) result.largest.push_back(v);
    }
  }
  return result;
}

// ---------------------------------------------------------------------------
// Areas

double union_area(std::span<const Point> centres, double radius) {
  const std::size_t n = centres.size();
  if (n == 0 || !(radius > 0.0)) return 0.0;

  // Work relative to the mean to keep the c*r*(sin - sin) terms well
  // conditioned (the area is translation invariant).
  Point origin = Point::Zero();
  for (const Point& c : centres) origin += c;
  origin /= static_cast<double>(n);
  std::vector<Point> c(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = centres[i] - origin;

  // Skip exact duplicates (keep the first occurrence).
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::tie(c[a].x(), c[a].y(), a) < std::tie(c[b].x(), c[b].y(), b);
  });
  std::vector<Point> unique;
  unique.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Point& p = c[order[k]];
    if (!unique.empty() && unique.back() == p) continue;
    unique.push_back(p);
  }

  const double r = radius;
  const double diameter = 2.0 * r;
  const double diameter_sq = diameter * diameter;
  // The discs that overlap disc i (closer than a diameter; the order does not
  // matter, the arcs are sorted).
  std::vector<std::vector<int>> overlapping(unique.size());
  for_near_pairs(unique, diameter, [&](int a, int b) {
    if ((unique[b] - unique[a]).squaredNorm() < diameter_sq) {
      overlapping[a].push_back(b);
      overlapping[b].push_back(a);
    }
  });
  double area = 0.0;
  std::vector<std::pair<double, double>> covered;
  for (std::size_t i = 0; i < unique.size(); ++i) {
    const Point& ci = unique[i];
    covered.clear();
    for (int j : overlapping[i]) {
      const Point delta = unique[j] - ci;
      const double d_sq = delta.squaredNorm();
      // Externally tangent or disjoint: at most one shared point, measure zero.
      if (d_sq >= diameter_sq) continue;
      const double d = std::sqrt(d_sq);
      const double half = std::acos(std::clamp(d / diameter, 0.0, 1.0));
      if (!(half > 0.0)) continue;
      const double phi = std::atan2(delta.y(), delta.x());  // (-pi, pi]
      double lo = phi - half;                               // width 2*half <= pi
      double hi = phi + half;
      if (lo < 0.0) {
        lo += kTwoPi;
        hi += kTwoPi;
      }
      if (hi > kTwoPi) {
        covered.emplace_back(lo, kTwoPi);
        covered.emplace_back(0.0, hi - kTwoPi);
      } else {
        covered.emplace_back(lo, hi);
      }
    }
    std::sort(covered.begin(), covered.end());
    double cursor = 0.0;
    for (const auto& [lo, hi] : covered) {
      if (lo > cursor) area += arc_term(ci, r, cursor, lo);
      cursor = std::max(cursor, hi);
      if (cursor >= kTwoPi) break;
    }
    if (cursor < kTwoPi) area += arc_term(ci, r, cursor, kTwoPi);
  }
  return area;
}

double area_upper_contribution(int k, double range) {
  if (k <= 0) return kPi * range * range;
  const int n = k + 1;
  const double longest_chord_factor =
      2.0 * std::sin(kPi * static_cast<double>(n / 2) / static_cast<double>(n));
  const double rho = range / longest_chord_factor;
  std::vector<Point> points;
  points.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = kTwoPi * static_cast<double>(i) / static_cast<double>(n);
    points.emplace_back(rho * std::cos(t), rho * std::sin(t));
  }
  return union_area(points, range) / static_cast<double>(n);
}

// Numeric stand-in for the growth rule of thesis appendix B: k+1 points on a
// triangular lattice (basis s*(1,0), s*(1/2, sqrt(3)/2)) grown compactly. Start
// at the lattice origin; repeatedly add the free lattice point nearest to the
// centroid of the points chosen so far. Distances are compared exactly in
// integer lattice arithmetic; ties are broken by the smallest angle of the
// point around the centroid in [0, 2*pi), then the smallest distance from the
// origin, then the lattice coordinates.
double area_packed_contribution(int k, double range, double spacing) {
  if (k <= 0) return kPi * range * range;
  const int n = k + 1;
  // A window of lattice coordinates |a|,|b| <= m is wide enough: the grown
  // cluster has a radius of about 0.53*s*sqrt(n), the window's inscribed disc
  // 0.87*s*m.
  const int m = 2 * static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))) + 4;
  const int side = 2 * m + 1;
  std::vector<char> taken(static_cast<std::size_t>(side * side), 0);
  auto cell = [&](int a, int b) { return static_cast<std::size_t>((a + m) * side + (b + m)); };

  const double half_sqrt3 = std::sqrt(3.0) / 2.0;
  std::vector<Point> points;
  points.reserve(static_cast<std::size_t>(n));
  std::int64_t sum_a = 0;
  std::int64_t sum_b = 0;
  auto choose = [&](int a, int b) {
    taken[cell(a, b)] = 1;
    sum_a += a;
    sum_b += b;
    points.emplace_back(spacing * (a + 0.5 * b), spacing * half_sqrt3 * b);
  };
  choose(0, 0);

  while (static_cast<int>(points.size()) < n) {
    const auto count = static_cast<std::int64_t>(points.size());
    // Key of a candidate; smaller is better.
    struct Key {
      std::int64_t dist_sq;  // count^2 * |p - centroid|^2 / s^2 (exact)
      double angle;
      std::int64_t origin_sq;
      int a;
      int b;
    };
    bool have = false;
    Key best{};
    for (int a = -m; a <= m; ++a) {
      for (int b = -m; b <= m; ++b) {
        if (taken[cell(a, b)]) continue;
        const std::int64_t da = count * a - sum_a;
        const std::int64_t db = count * b - sum_b;
        const std::int64_t dist_sq = da * da + da * db + db * db;
        if (have && dist_sq > best.dist_sq) continue;
        double angle = std::atan2(half_sqrt3 * static_cast<double>(db),
                                  static_cast<double>(da) + 0.5 * static_cast<double>(db));
        if (angle < 0.0) angle += kTwoPi;
        const std::int64_t origin_sq = std::int64_t{a} * a + std::int64_t{a} * b + std::int64_t{b} * b;
        const Key key{dist_sq, angle, origin_sq, a, b};
        if (!have || std::tie(key.dist_sq, key.angle, key.origin_sq, key.a, key.b) <
                         std::tie(best.dist_sq, best.angle, best.origin_sq, best.a, best.b)) {
          best = key;
          have = true;
        }
      }
    }
    choose(best.a, best.b);
  }
  return union_area(points, range) / static_cast<double>(n);
}

// ---------------------------------------------------------------------------
// Shape

Point centroid(std::span<const Point> points) {
  if (points.empty()) return Point::Zero();
  Point sum = Point::Zero();
  for (const Point& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

double axial_ratio(std::span<const Point> points) {
  const Point c = centroid(points);
  double to_horizontal = 0.0;  // sum of (y - cy)^2
  double to_vertical = 0.0;    // sum of (x - cx)^2
  for (const Point& p : points) {
    const double dx = p.x() - c.x();
    const double dy = p.y() - c.y();
    to_horizontal += dy * dy;
    to_vertical += dx * dx;
  }
  if (to_vertical == 0.0) {
    return to_horizontal == 0.0 ? 1.0 : std::numeric_limits<double>::infinity();
  }
  return to_horizontal / to_vertical;
}

DistanceSpread distance_spread(std::span<const Point> points, const Point& centre) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (points.empty()) return {kNaN, kNaN};
  double sum = 0.0;
  for (const Point& p : points) sum += (p - centre).norm();
  const double n = static_cast<double>(points.size());
  const double mean = sum / n;
  // Second pass: the variance of values that are all near the mean stays exact.
  double squares = 0.0;
  for (const Point& p : points) {
    const double d = (p - centre).norm() - mean;
    squares += d * d;
  }
  return {mean, std::sqrt(squares / n)};
}

double mean_min_distance(std::span<const Point> from, std::span<const Point> to) {
  if (from.empty() || to.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (const Point& a : from) {
    double best = std::numeric_limits<double>::infinity();
    for (const Point& b : to) best = std::min(best, (a - b).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(from.size());
}

}  // namespace swarm::monitor
