// The radio medium and the robots' sensors, as pure geometry (no DDS, no Box2D).
// Units: positions in units, headings in radians (counter-clockwise from +x).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <utility>
#include <vector>

#include "scenario/scenario.hpp"

namespace swarm::world {

using Point = Eigen::Vector2d;

struct Pose {
  Point position{0.0, 0.0};
  double theta = 0.0;  ///< radians
};

/// Uniform grid over the plane for fixed-radius neighbour queries: O(N) build
/// (counting sort into a dense cell table; an O(N log N) sorted-key fallback when
/// the points are spread over far more cells than there are points), O(neighbours)
/// query. Cell size = the query radius.
/// The grid does not copy the points: `points` must outlive the grid and must not
/// be modified while the grid is used (rebuild it after the points move).
/// Distances are compared inclusively: |p_j - q|^2 <= radius^2.
/// Coordinates may be negative (cells use floor division).
class SpatialGrid {
 public:
  /// Throws std::invalid_argument unless cell_size is finite and > 0.
  SpatialGrid(std::span<const Point> points, double cell_size);
  /// Calls f(j) for every j != i with |p_j - p_i| <= radius, in ascending order
  /// of j. Fast path for radius <= cell size (3x3 cells, no allocation); a larger
  /// radius is still answered correctly, only slower. A negative radius finds
  /// nothing. Precondition: 0 <= i < size(). Filtering (e.g. alive robots) is
  /// left to f.
  template <class F>
  void for_each_within(int i, double radius, F&& f) const;
  /// Indices j != i within radius, ascending. Throws std::out_of_range for a bad i.
  std::vector<int> within(int i, double radius) const;
  /// Indices of points within radius of an arbitrary point q, ascending.
  std::vector<int> within_point(const Point& q, double radius) const;

  std::size_t size() const { return points_.size(); }
  double cell_size() const { return cell_; }

 private:
  // Points are grouped by cell; a cell's points are one contiguous, index-ascending
  // run of order_. Dense mode: cells of the points' bounding box in row-major order,
  // run of cell c = [start_[c], start_[c+1]). Sparse mode: order_ sorted by
  // (cell key, index) and keys_ holds the key of each entry (binary search).
  // A query merges the runs of the 3x3 cells around the query point.
  static constexpr std::int64_t kMaxCell = std::int64_t{1} << 30;  // |cell coordinate| clamp
  // Cells are looked up with a slightly larger size than cell_, so that rounding
  // in floor(x / cell) can never put a neighbour at distance == cell_ two cells away.
  static constexpr double kCellSlack = 1e-9;

  std::int64_t cell_coord(double v) const;
  static std::uint64_t key_of(std::int64_t cx, std::int64_t cy);
  /// [begin, end) in order_ of the points in cell (cx, cy).
  std::pair<int, int> cell_run(std::int64_t cx, std::int64_t cy) const;
  template <class F>
  void visit(const Point& q, double radius, int skip, F& f) const;
  /// Slow path (radius > cell size): candidates collected, sorted, filtered.
  std::vector<int> collect_wide(const Point& q, double radius, int skip) const;

  std::span<const Point> points_;
  double cell_;                      // requested cell size
  double inv_lookup_;                // 1 / (cell_ * (1 + kCellSlack))
  std::vector<int> order_;           // point indices grouped by cell, see above
  bool dense_ = false;
  std::int64_t cx0_ = 0, cy0_ = 0;   // dense: lowest cell coordinates
  std::int64_t w_ = 0, h_ = 0;       // dense: bounding box size in cells
  std::vector<int> start_;           // dense: w_ * h_ + 1 run starts
  std::vector<std::uint64_t> keys_;  // sparse: cell key per order_ entry (ascending)
};

inline std::int64_t SpatialGrid::cell_coord(double v) const {
  double c = std::floor(v * inv_lookup_);
  // Clamp (also maps NaN to the lower bound; a NaN point is never within range).
  if (!(c >= static_cast<double>(-kMaxCell))) c = static_cast<double>(-kMaxCell);
  if (c > static_cast<double>(kMaxCell)) c = static_cast<double>(kMaxCell);
  return static_cast<std::int64_t>(c);
}

inline std::uint64_t SpatialGrid::key_of(std::int64_t cx, std::int64_t cy) {
  // Offset so that unsigned key order == lexicographic (cx, cy) order.
  const auto ux = static_cast<std::uint64_t>(cx + (std::int64_t{1} << 31));
  const auto uy = static_cast<std::uint64_t>(cy + (std::int64_t{1} << 31));
  return (ux << 32) | uy;
}

inline std::pair<int, int> SpatialGrid::cell_run(std::int64_t cx, std::int64_t cy) const {
  if (dense_) {
    const std::int64_t x = cx - cx0_;
    const std::int64_t y = cy - cy0_;
    if (x < 0 || y < 0 || x >= w_ || y >= h_) return {0, 0};
    const auto c = static_cast<std::size_t>(y * w_ + x);
    return {start_[c], start_[c + 1]};
  }
  const std::uint64_t k = key_of(cx, cy);
  const auto first = std::lower_bound(keys_.begin(), keys_.end(), k);
  auto last = first;
  while (last != keys_.end() && *last == k) ++last;
  return {static_cast<int>(first - keys_.begin()), static_cast<int>(last - keys_.begin())};
}

template <class F>
void SpatialGrid::visit(const Point& q, double radius, int skip, F& f) const {
  if (!(radius >= 0.0) || points_.empty()) return;
  const double r2 = radius * radius;
  if (radius > cell_) {
    for (const int j : collect_wide(q, radius, skip)) f(j);
    return;
  }
  const std::int64_t cx = cell_coord(q.x());
  const std::int64_t cy = cell_coord(q.y());
  std::array<int, 9> cur{};
  std::array<int, 9> end{};
  int runs = 0;
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const auto [b, e] = cell_run(cx + dx, cy + dy);
      if (b < e) {
        cur[static_cast<std::size_t>(runs)] = b;
        end[static_cast<std::size_t>(runs)] = e;
        ++runs;
      }
    }
  }
  // Usual case: few hits. Filter into a small buffer, insertion-sort, report.
  constexpr int kBuf = 64;
  std::array<int, kBuf> hits;
  int nhits = 0;
  bool overflow = false;
  for (int r = 0; r < runs && !overflow; ++r) {
    const auto rs = static_cast<std::size_t>(r);
    for (int t = cur[rs]; t < end[rs]; ++t) {
      const int j = order_[static_cast<std::size_t>(t)];
      if (j == skip || !((points_[static_cast<std::size_t>(j)] - q).squaredNorm() <= r2)) continue;
      if (nhits == kBuf) {
        overflow = true;
        break;
      }
      int pos = nhits++;
      while (pos > 0 && hits[static_cast<std::size_t>(pos - 1)] > j) {
        hits[static_cast<std::size_t>(pos)] = hits[static_cast<std::size_t>(pos - 1)];
        --pos;
      }
      hits[static_cast<std::size_t>(pos)] = j;
    }
  }
  if (!overflow) {
    for (int h = 0; h < nhits; ++h) f(hits[static_cast<std::size_t>(h)]);
    return;
  }
  // Crowded: k-way merge of the index-ascending runs (no allocation).
  while (runs > 0) {
    int best = 0;
    for (int r = 1; r < runs; ++r) {
      if (order_[static_cast<std::size_t>(cur[static_cast<std::size_t>(r)])] <
          order_[static_cast<std::size_t>(cur[static_cast<std::size_t>(best)])]) {
        best = r;
      }
    }
    const auto bs = static_cast<std::size_t>(best);
    const int j = order_[static_cast<std::size_t>(cur[bs])];
    if (++cur[bs] == end[bs]) {
      const auto ls = static_cast<std::size_t>(runs - 1);
      cur[bs] = cur[ls];
      end[bs] = end[ls];
      --runs;
    }
    if (j != skip && (points_[static_cast<std::size_t>(j)] - q).squaredNorm() <= r2) f(j);
  }
}

template <class F>
void SpatialGrid::for_each_within(int i, double radius, F&& f) const {
  visit(points_[static_cast<std::size_t>(i)], radius, i, f);
}

/// Receivers of a broadcast by `sender`: every alive robot j != sender whose
/// centre is within `range` of the sender's, minus those dropped by loss. One
/// Bernoulli(loss) draw per in-range receiver, in ascending receiver order, from `rng`.
/// Returns ascending receiver ids.
/// Draw rule: a receiver is dropped when std::uniform_real_distribution<double>(0, 1)
/// gives a value < loss. No draw at all happens when loss <= 0 (rng untouched);
/// for loss > 0 exactly one draw per in-range alive receiver (also when loss >= 1).
/// With `mode` per_broadcast (readings.message_loss) there is instead one draw per
/// broadcast of an alive sender, before the receivers are looked up: all of them
/// or none hear it. A dead sender reaches no one (no draws). `grid` must be built over `positions`;
/// `alive` has one entry per robot (non-zero = alive). Throws std::invalid_argument
/// on size mismatches or a bad sender id.
std::vector<int> radio_receivers(const SpatialGrid& grid, std::span<const Point> positions,
                                 std::span<const std::uint8_t> alive, int sender, double range,
                                 double loss, std::mt19937_64& rng,
                                 scenario::MessageLoss mode = scenario::MessageLoss::kPerDelivery);

struct IrReading {
  bool front_left = false;   ///< bearing in [0, 90] degrees
  bool front_right = false;  ///< bearing in [-90, 0) degrees
  bool back = false;         ///< |bearing| > 135 degrees
  bool operator==(const IrReading&) const = default;
};

/// Noise-free IR reading of robot i. Another robot j triggers the sensor whose
/// sector holds the bearing of j's centre when centres are within `ir_range`
/// (world_server/README.md "The sensors"). An obstacle triggers the sector holding the bearing of its
/// closest point when that point lies within ir_range - body_radius of i's centre.
/// Bearings are relative to poses[i].theta, wrapped to (-pi, pi]; bearings in
/// (90, 135] degrees (either side) trigger nothing. A robot or obstacle covering
/// i's centre (coincident centre, centre inside or on the obstacle) turns all three
/// on. `grid` must be built over the poses' positions. Every robot in `poses`
/// counts (filter the dead ones beforehand if they should not be seen).
IrReading sense_ir(int i, std::span<const Pose> poses, const SpatialGrid& grid, double ir_range,
                   double body_radius, std::span<const scenario::Obstacle> obstacles);

/// Noise-free light reading: true when the segment from robot i's centre to the
/// beacon crosses no other robot's body (disc of body_radius) and no obstacle.
/// Touching counts as crossing: blocked when the segment's distance to another
/// centre is <= body_radius, to a disc's centre <= radius, or when it meets or lies
/// inside a polygon. O(robots + obstacle vertices).
bool sense_light(int i, std::span<const Pose> poses, double body_radius, const Point& beacon,
                 std::span<const scenario::Obstacle> obstacles);

}  // namespace swarm::world
