// Pure geometry and graph measures of a swarm (monitor/README.md "The measures"). No DDS.
// Positions are in units; the communication graph has an edge between two
// robots whose centres are within `range` (inclusive).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace swarm::monitor {

using Point = Eigen::Vector2d;

/// Undirected communication graph over points; vertex i is points[i].
class CommGraph {
 public:
  CommGraph(std::span<const Point> points, double range);
  /// Builds from an explicit edge list (for tests); vertices 0..n-1.
  CommGraph(int n, const std::vector<std::pair<int, int>>& edges);

  int size() const { return static_cast<int>(adjacency_.size()); }
  const std::vector<int>& neighbours(int v) const { return adjacency_[v]; }
  int degree(int v) const { return static_cast<int>(adjacency_[v].size()); }
  int edge_count() const;
  bool adjacent(int a, int b) const;

 private:
  std::vector<std::vector<int>> adjacency_;  // sorted neighbour lists
};

struct Components {
  std::vector<int> label;     ///< component label per vertex, 0..count-1
  int count = 0;              ///< number of components (0 for an empty graph)
  std::vector<int> largest;   ///< vertices of the largest component, ascending (ties: lowest label)
};

Components connected_components(const CommGraph& g);

/// Minimum number of edges whose removal disconnects g. 0 if g is disconnected
/// or has fewer than 2 vertices.
int edge_connectivity(const CommGraph& g);

/// Minimum number of vertices whose removal disconnects g (K_n: n-1).
/// 0 if g is disconnected or has fewer than 2 vertices.
int vertex_connectivity(const CommGraph& g);

/// Both connectivities of g, as edge_connectivity() and vertex_connectivity()
/// give them; cheaper than the two calls, since kappa <= lambda <= min degree
/// (kappa = min degree settles lambda with no flow at all).
/// connectivity.cpp: a bridge or cut vertex is found in linear time; otherwise
/// Esfahanian-Hakimi (vertex) and a dominating set (edge), over unit-capacity
/// shortest augmenting paths, each flow stopped at the best cut found so far.
/// At 1,000 robots (Release, tests/bench/sample_bench.cpp): under 3 ms at mean
/// degree 12, 0.3 ms for a real run's sample (degree 27, kappa = lambda = 6).
struct Connectivity {
  int edge = 0;
  int vertex = 0;
};
Connectivity connectivity(const CommGraph& g);

/// Exact area of the union of discs of equal radius around `centres` (Green's
/// theorem over the uncovered boundary arcs; exact duplicates count once;
/// O(n^2 log n)). 0 for no centres or a non-positive radius.
double union_area(std::span<const Point> centres, double radius);

/// Upper-bound contribution a(k) of a robot with degree k (thesis appendix A):
/// union area of k+1 discs of radius R whose centres lie evenly on the largest
/// circle that keeps them all within R of each other, divided by k+1.
double area_upper_contribution(int k, double range);

/// Packed contribution l(k) (thesis appendix B, its "lower bound"; a bound only
/// while no two robots are closer than `spacing`): union area of k+1 discs of
/// radius R centred on a triangular grid of spacing `spacing` (the avoidance
/// range), grown as compactly as possible, divided by k+1.
/// Numeric stand-in for the appendix B growth rule: starting from one lattice
/// point, the free lattice point nearest to the centroid of the points chosen
/// so far is added (exact integer distances; ties: smallest angle around the
/// centroid, then nearest the start point). Checked against the appendix
/// (area_test.cpp): it grows the thesis's triangle (3) and its hexagons of
/// alternating sides 1:1, 2:1, 3:2, 4:3 (7, 12, 27, 48 robots) exactly; at the
/// sizes between (6, 18, 36, 60) it finds a cluster slightly more compact than
/// the thesis's, so l(k) is lower by less than 1 %.
/// Note l(k) <= a(k) only while the a(k) ring respects the spacing well enough
/// (R = 40, spacing 8: k <= 27).
double area_packed_contribution(int k, double range, double spacing);

Point centroid(std::span<const Point> points);

/// Mean and population standard deviation (divided by n) of the distances from
/// `points` to `centre`, in units; both NaN when there are no points.
struct DistanceSpread {
  double mean;
  double sd;
};
DistanceSpread distance_spread(std::span<const Point> points, const Point& centre);

/// Mean over the points of `from` of the distance to the nearest point of `to`
/// (thesis ch. 6.1.2, d_min from group G to group G'), in units. A point present
/// in both sets counts its own distance 0. NaN when either set is empty.
double mean_min_distance(std::span<const Point> from, std::span<const Point> to);

/// Sum of squared distances to the horizontal line through the centroid over the
/// sum to the vertical line (> 1: elongated north-south). 1 when both are 0;
/// +infinity when only the sum to the vertical line is 0 (points on a vertical line).
double axial_ratio(std::span<const Point> points);

}  // namespace swarm::monitor
