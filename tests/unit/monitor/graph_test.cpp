// Communication graph and connectivity measures (monitor/core/geometry.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "monitor/core/geometry.hpp"

namespace swarm::monitor {
namespace {

using Edges = std::vector<std::pair<int, int>>;

CommGraph path(int n) {
  Edges e;
  for (int i = 0; i + 1 < n; ++i) e.emplace_back(i, i + 1);
  return CommGraph(n, e);
}

CommGraph cycle(int n) {
  Edges e;
  for (int i = 0; i < n; ++i) e.emplace_back(i, (i + 1) % n);
  return CommGraph(n, e);
}

CommGraph complete(int n) {
  Edges e;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) e.emplace_back(i, j);
  return CommGraph(n, e);
}

// ---- brute-force references for small graphs (n <= ~12) -------------------

bool connected_without(const CommGraph& g, std::uint32_t removed) {
  const int n = g.size();
  int start = -1;
  int remaining = 0;
  for (int v = 0; v < n; ++v) {
    if (!(removed >> v & 1U)) {
      ++remaining;
      if (start < 0) start = v;
    }
  }
  if (remaining <= 1) return true;
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  std::vector<int> stack{start};
  seen[start] = 1;
  int reached = 0;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    ++reached;
    for (int w : g.neighbours(v)) {
      if (!seen[w] && !(removed >> w & 1U)) {
        seen[w] = 1;
        stack.push_back(w);
      }
    }
  }
  return reached == remaining;
}

int brute_edge_connectivity(const CommGraph& g) {
  const int n = g.size();
  if (n < 2 || !connected_without(g, 0)) return 0;
  int best = g.edge_count();
  // Every non-trivial cut (S, V\S) with vertex 0 in S.
  for (std::uint32_t s = 1; s < (1U << n); s += 2) {
    if (s == (1U << n) - 1) continue;
    int cut = 0;
    for (int v = 0; v < n; ++v) {
      if (!(s >> v & 1U)) continue;
      for (int w : g.neighbours(v))
        if (!(s >> w & 1U)) ++cut;
    }
    best = std::min(best, cut);
  }
  return best;
}

int brute_vertex_connectivity(const CommGraph& g) {
  const int n = g.size();
  if (n < 2 || !connected_without(g, 0)) return 0;
  int best = n - 1;
  for (std::uint32_t x = 1; x < (1U << n); ++x) {
    const int size = __builtin_popcount(x);
    if (size >= best || n - size < 2) continue;
    if (!connected_without(g, x)) best = size;
  }
  return best;
}

// ---- known graphs ----------------------------------------------------------

TEST(CommGraph, EdgeListConstructorNormalises) {
  const CommGraph g(4, {{0, 1}, {1, 0}, {2, 2}, {1, 3}, {3, 1}});
  EXPECT_EQ(g.size(), 4);
  EXPECT_EQ(g.edge_count(), 2);
  EXPECT_TRUE(g.adjacent(0, 1));
  EXPECT_TRUE(g.adjacent(3, 1));
  EXPECT_FALSE(g.adjacent(2, 2));
  EXPECT_FALSE(g.adjacent(0, 3));
  EXPECT_EQ(g.neighbours(1), (std::vector<int>{0, 3}));
  EXPECT_EQ(g.degree(2), 0);
}

TEST(CommGraph, EdgeListRejectsOutOfRange) {
  EXPECT_THROW(CommGraph(2, {{0, 2}}), std::invalid_argument);
  EXPECT_THROW(CommGraph(2, {{-1, 0}}), std::invalid_argument);
}

TEST(CommGraph, FromPointsRangeIsInclusive) {
  const std::vector<Point> pts{{0.0, 0.0}, {40.0, 0.0}, {80.0, 0.0}, {80.0, 40.000001}, {0.0, 30.0}};
  const CommGraph g(pts, 40.0);
  EXPECT_EQ(g.size(), 5);
  EXPECT_TRUE(g.adjacent(0, 1));   // exactly at range
  EXPECT_TRUE(g.adjacent(1, 2));   // exactly at range
  EXPECT_FALSE(g.adjacent(0, 2));  // 80 apart
  EXPECT_FALSE(g.adjacent(2, 3));  // just beyond range
  EXPECT_TRUE(g.adjacent(0, 4));
  EXPECT_FALSE(g.adjacent(4, 1));  // sqrt(40^2 + 30^2) = 50 apart
  EXPECT_EQ(g.neighbours(0), (std::vector<int>{1, 4}));

  const std::vector<Point> diagonal{{0.0, 0.0}, {24.0, 32.0}};  // exactly 40 apart
  EXPECT_EQ(CommGraph(diagonal, 40.0).edge_count(), 1);
  EXPECT_EQ(CommGraph(diagonal, 39.999).edge_count(), 0);
}

TEST(CommGraph, FromPointsSymmetricSorted) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  std::vector<Point> pts;
  for (int i = 0; i < 60; ++i) pts.emplace_back(u(rng), u(rng));
  const CommGraph g(pts, 25.0);
  int pairs = 0;
  for (int a = 0; a < g.size(); ++a) {
    EXPECT_TRUE(std::is_sorted(g.neighbours(a).begin(), g.neighbours(a).end()));
    for (int b = 0; b < g.size(); ++b) {
      if (a == b) continue;
      const bool within = (pts[a] - pts[b]).norm() <= 25.0;
      EXPECT_EQ(g.adjacent(a, b), within);
      if (within && a < b) ++pairs;
    }
  }
  EXPECT_EQ(g.edge_count(), pairs);
}

TEST(Connectivity, Path) {
  for (int n : {2, 3, 5, 10}) {
    const CommGraph g = path(n);
    EXPECT_EQ(edge_connectivity(g), 1) << n;
    EXPECT_EQ(vertex_connectivity(g), 1) << n;
    EXPECT_EQ(connected_components(g).count, 1);
  }
}

TEST(Connectivity, Cycle) {
  for (int n : {3, 4, 7, 20}) {
    const CommGraph g = cycle(n);
    EXPECT_EQ(edge_connectivity(g), 2) << n;
    EXPECT_EQ(vertex_connectivity(g), 2) << n;
  }
}

TEST(Connectivity, Complete) {
  for (int n : {2, 3, 4, 6, 12}) {
    const CommGraph g = complete(n);
    EXPECT_EQ(edge_connectivity(g), n - 1) << n;
    EXPECT_EQ(vertex_connectivity(g), n - 1) << n;
  }
}

TEST(Connectivity, TwoTrianglesJoinedByBridge) {
  const CommGraph g(6, {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {2, 3}});
  EXPECT_EQ(edge_connectivity(g), 1);
  EXPECT_EQ(vertex_connectivity(g), 1);
}

TEST(Connectivity, TwoK4SharingCutVertex) {
  // K4 on {0,1,2,3} and K4 on {3,4,5,6}; vertex 3 is a cut vertex.
  Edges e;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      e.emplace_back(i, j);
      e.emplace_back(i + 3, j + 3);
    }
  const CommGraph g(7, e);
  EXPECT_EQ(vertex_connectivity(g), 1);
  // Separating one K4 (minus the shared vertex) needs its 3 edges to vertex 3.
  EXPECT_EQ(edge_connectivity(g), 3);
}

TEST(Connectivity, CompleteBipartiteAndWheel) {
  Edges k34;
  for (int i = 0; i < 3; ++i)
    for (int j = 3; j < 7; ++j) k34.emplace_back(i, j);
  const CommGraph k(7, k34);
  EXPECT_EQ(edge_connectivity(k), 3);
  EXPECT_EQ(vertex_connectivity(k), 3);

  Edges wheel;
  for (int i = 1; i <= 6; ++i) {
    wheel.emplace_back(0, i);
    wheel.emplace_back(i, i % 6 + 1);
  }
  const CommGraph w(7, wheel);
  EXPECT_EQ(edge_connectivity(w), 3);
  EXPECT_EQ(vertex_connectivity(w), 3);
}

TEST(Connectivity, VertexLowerThanEdge) {
  // Two K5 glued at two vertices: kappa = 2, lambda = 4 (min degree is 4).
  Edges e;
  const int a[5] = {0, 1, 2, 3, 4};
  const int b[5] = {3, 4, 5, 6, 7};
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) {
      e.emplace_back(a[i], a[j]);
      e.emplace_back(b[i], b[j]);
    }
  const CommGraph g(8, e);
  EXPECT_EQ(vertex_connectivity(g), 2);
  EXPECT_EQ(edge_connectivity(g), brute_edge_connectivity(g));
}

TEST(Connectivity, Disconnected) {
  // Triangle {0,1,2}, edge {3,4}, K4 {5,6,7,8}, isolated 9.
  const CommGraph g(10, {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {5, 6}, {5, 7}, {5, 8}, {6, 7}, {6, 8}, {7, 8}});
  const Components c = connected_components(g);
  EXPECT_EQ(c.count, 4);
  EXPECT_EQ(c.largest, (std::vector<int>{5, 6, 7, 8}));
  ASSERT_EQ(c.label.size(), 10U);
  EXPECT_EQ(c.label[0], c.label[2]);
  EXPECT_NE(c.label[0], c.label[3]);
  EXPECT_EQ(c.label[5], c.label[8]);
  for (int l : c.label) {
    EXPECT_GE(l, 0);
    EXPECT_LT(l, c.count);
  }
  EXPECT_EQ(edge_connectivity(g), 0);
  EXPECT_EQ(vertex_connectivity(g), 0);
}

TEST(Connectivity, LargestComponentTieTakesLowestLabel) {
  const CommGraph g(5, {{3, 4}, {0, 2}});
  const Components c = connected_components(g);
  EXPECT_EQ(c.count, 3);
  EXPECT_EQ(c.largest, (std::vector<int>{0, 2}));
  EXPECT_EQ(c.label[0], 0);  // labels in order of the lowest vertex
  EXPECT_EQ(c.label[1], 1);
  EXPECT_EQ(c.label[3], 2);
}

TEST(Connectivity, SingleVertexAndEmpty) {
  const CommGraph one(1, {});
  const Components c1 = connected_components(one);
  EXPECT_EQ(c1.count, 1);
  EXPECT_EQ(c1.largest, (std::vector<int>{0}));
  EXPECT_EQ(edge_connectivity(one), 0);
  EXPECT_EQ(vertex_connectivity(one), 0);

  const CommGraph none(0, {});
  const Components c0 = connected_components(none);
  EXPECT_EQ(c0.count, 0);
  EXPECT_TRUE(c0.largest.empty());
  EXPECT_TRUE(c0.label.empty());
  EXPECT_EQ(edge_connectivity(none), 0);
  EXPECT_EQ(vertex_connectivity(none), 0);

  const CommGraph two_isolated(2, {});
  EXPECT_EQ(edge_connectivity(two_isolated), 0);
  EXPECT_EQ(vertex_connectivity(two_isolated), 0);
}

TEST(Connectivity, MatchesBruteForceOnRandomGraphs) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked_connected = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 9);  // 2..10
    const double p = 0.2 + 0.7 * u(rng);
    Edges e;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (u(rng) < p) e.emplace_back(i, j);
    const CommGraph g(n, e);
    const int lambda = edge_connectivity(g);
    const int kappa = vertex_connectivity(g);
    ASSERT_EQ(lambda, brute_edge_connectivity(g)) << "trial " << trial;
    ASSERT_EQ(kappa, brute_vertex_connectivity(g)) << "trial " << trial;
    // Whitney: kappa <= lambda <= delta.
    int delta = n;
    for (int v = 0; v < n; ++v) delta = std::min(delta, g.degree(v));
    EXPECT_LE(kappa, lambda);
    EXPECT_LE(lambda, delta);
    if (lambda > 0) ++checked_connected;
  }
  EXPECT_GT(checked_connected, 100);
}

TEST(Connectivity, MatchesBruteForceOnGeometricGraphs) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0.0, 60.0);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 4 + trial % 9;  // 4..12
    std::vector<Point> pts;
    for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng));
    const CommGraph g(pts, 40.0);
    ASSERT_EQ(edge_connectivity(g), brute_edge_connectivity(g)) << "trial " << trial;
    ASSERT_EQ(vertex_connectivity(g), brute_vertex_connectivity(g)) << "trial " << trial;
  }
}

// Ring of `cliques` copies of K10; consecutive cliques are joined by 3 disjoint
// edges, so cutting the ring needs two links: lambda = kappa = 6.
CommGraph ring_of_cliques(int cliques) {
  const int size = 10;
  Edges e;
  for (int c = 0; c < cliques; ++c) {
    const int base = c * size;
    for (int i = 0; i < size; ++i)
      for (int j = i + 1; j < size; ++j) e.emplace_back(base + i, base + j);
    const int next = ((c + 1) % cliques) * size;
    for (int i = 0; i < 3; ++i) e.emplace_back(base + i, next + 5 + i);
  }
  return CommGraph(cliques * size, e);
}

TEST(Connectivity, LargeGraphs) {
#ifdef NDEBUG
  const int cliques = 100;  // 1000 vertices: about 3 s in Release
#else
  const int cliques = 20;  // unoptimised Boost.Graph is ~50x slower
#endif
  const int n = cliques * 10;
  const CommGraph g = ring_of_cliques(cliques);
  const Components comp = connected_components(g);
  EXPECT_EQ(comp.count, 1);
  EXPECT_EQ(comp.largest.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(edge_connectivity(g), 6);
  EXPECT_EQ(vertex_connectivity(g), 6);
  // Cutting the link between the last and the first clique leaves a path of
  // cliques: lambda = kappa = 3.
  Edges path_edges;
  for (int v = 0; v < n; ++v)
    for (int w : g.neighbours(v))
      if (v < w && !(v < 10 && w >= n - 10)) path_edges.emplace_back(v, w);
  const CommGraph cut(n, path_edges);
  EXPECT_EQ(cut.edge_count(), g.edge_count() - 3);
  EXPECT_EQ(edge_connectivity(cut), 3);
  EXPECT_EQ(vertex_connectivity(cut), 3);
}

}  // namespace
}  // namespace swarm::monitor
