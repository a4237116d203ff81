// The fast connectivities (monitor/core/connectivity.cpp) against Boost.Graph
// references on many random graphs of up to 150 vertices: Boost's
// edge_connectivity, and the monitor's former vertex connectivity
// (Esfahanian-Hakimi over Boykov-Kolmogorov max flows, no shortcut). The
// brute-force checks of graph_test.cpp cover graphs of up to 12 vertices.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <random>
#include <utility>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#endif
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/edge_connectivity.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "monitor/core/geometry.hpp"

namespace swarm::monitor {
namespace {

using Edges = std::vector<std::pair<int, int>>;

// ---- references --------------------------------------------------------------

int reference_edge_connectivity(const CommGraph& g) {
  if (g.size() < 2 || connected_components(g).count != 1) return 0;
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  Graph bg(static_cast<std::size_t>(g.size()));
  for (int v = 0; v < g.size(); ++v)
    for (int w : g.neighbours(v))
      if (v < w) boost::add_edge(static_cast<std::size_t>(v), static_cast<std::size_t>(w), bg);
  std::vector<boost::graph_traits<Graph>::edge_descriptor> cut;
  return static_cast<int>(boost::edge_connectivity(bg, std::back_inserter(cut)));
}

/// Local vertex connectivity by Boykov-Kolmogorov on the split network
/// (v_in = 2v -> v_out = 2v+1 of capacity 1, edges of capacity n).
class ReferenceFlows {
 public:
  explicit ReferenceFlows(const CommGraph& g) : net_(2 * static_cast<std::size_t>(g.size())) {
    const long big = g.size();
    for (int v = 0; v < g.size(); ++v) {
      add_arc(2 * v, 2 * v + 1, 1);
      for (int w : g.neighbours(v)) add_arc(2 * v + 1, 2 * w, big);
    }
  }

  int local(int s, int t) {
    const std::size_t n = num_vertices(net_);
    std::vector<Edge> pred(n);
    std::vector<boost::default_color_type> colour(n);
    std::vector<long> dist(n);
    const auto index = get(boost::vertex_index, net_);
    return static_cast<int>(boost::boykov_kolmogorov_max_flow(
        net_, get(&Arc::capacity, net_), get(&Arc::residual, net_), get(&Arc::reverse, net_),
        boost::make_iterator_property_map(pred.begin(), index),
        boost::make_iterator_property_map(colour.begin(), index),
        boost::make_iterator_property_map(dist.begin(), index), index, 2 * s + 1, 2 * t));
  }

 private:
  using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
  using Edge = Traits::edge_descriptor;
  struct Arc {
    long capacity = 0;
    long residual = 0;
    Edge reverse;
  };
  using Net = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property, Arc>;

  void add_arc(int from, int to, long capacity) {
    const Edge f = boost::add_edge(static_cast<std::size_t>(from), static_cast<std::size_t>(to), net_).first;
    const Edge b = boost::add_edge(static_cast<std::size_t>(to), static_cast<std::size_t>(from), net_).first;
    net_[f].capacity = capacity;
    net_[f].reverse = b;
    net_[b].reverse = f;
  }

  Net net_;
};

/// Esfahanian-Hakimi with every local connectivity computed in full.
int reference_vertex_connectivity(const CommGraph& g) {
  const int n = g.size();
  if (n < 2 || connected_components(g).count != 1) return 0;
  if (g.edge_count() == n * (n - 1) / 2) return n - 1;
  int v = 0;
  for (int u = 1; u < n; ++u)
    if (g.degree(u) < g.degree(v)) v = u;
  int best = g.degree(v);
  ReferenceFlows flows(g);
  for (int t = 0; t < n; ++t)
    if (t != v && !g.adjacent(v, t)) best = std::min(best, flows.local(v, t));
  const auto& nb = g.neighbours(v);
  for (std::size_t a = 0; a < nb.size(); ++a)
    for (std::size_t b = a + 1; b < nb.size(); ++b)
      if (!g.adjacent(nb[a], nb[b])) best = std::min(best, flows.local(nb[a], nb[b]));
  return best;
}

// ---- random graphs -------------------------------------------------------------

/// n points uniform in a square whose side gives about `degree` neighbours within 40.
CommGraph geometric(std::mt19937& rng, int n, double degree) {
  const double side = 40.0 * std::sqrt(3.14159 * n / degree);
  std::uniform_real_distribution<double> u(0.0, side);
  std::vector<Point> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng));
  return CommGraph(pts, 40.0);
}

/// Two dense random clusters joined only through `gates` vertices (each adjacent
/// to a few of both) and `links` direct edges: planted cuts below the minimum degree.
CommGraph two_clusters(std::mt19937& rng, int half, int gates, int links) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 2 * half + gates;
  Edges e;
  for (int c = 0; c < 2; ++c)
    for (int i = 0; i < half; ++i)
      for (int j = i + 1; j < half; ++j)
        if (u(rng) < 0.6) e.emplace_back(c * half + i, c * half + j);
  auto member = [&](int c) { return c * half + static_cast<int>(rng() % static_cast<unsigned>(half)); };
  for (int gte = 0; gte < gates; ++gte) {
    const int v = 2 * half + gte;
    for (int k = 0; k < 3; ++k) {
      e.emplace_back(v, member(0));
      e.emplace_back(v, member(1));
    }
  }
  for (int l = 0; l < links; ++l) e.emplace_back(member(0), member(1));
  return CommGraph(n, e);
}

CommGraph gnp(std::mt19937& rng, int n, double p) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Edges e;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (u(rng) < p) e.emplace_back(i, j);
  return CommGraph(n, e);
}

/// Checks the three entry points against the references; returns kappa.
int expect_matches(const CommGraph& g, int trial) {
  const int lambda = reference_edge_connectivity(g);
  const int kappa = reference_vertex_connectivity(g);
  EXPECT_EQ(edge_connectivity(g), lambda) << "trial " << trial;
  EXPECT_EQ(vertex_connectivity(g), kappa) << "trial " << trial;
  const Connectivity both = connectivity(g);
  EXPECT_EQ(both.edge, lambda) << "trial " << trial;
  EXPECT_EQ(both.vertex, kappa) << "trial " << trial;
  return kappa;
}

#ifdef NDEBUG
constexpr int kTrials = 150;
#else
constexpr int kTrials = 30;  // unoptimised Boost.Graph is much slower
#endif

TEST(FastConnectivity, MatchesBoostOnGeometricGraphs) {
  std::mt19937 rng(2024);
  std::vector<int> seen(16, 0);
  for (int trial = 0; trial < kTrials; ++trial) {
    const int n = 20 + static_cast<int>(rng() % 131);           // 20..150
    const double degree = 4.0 + static_cast<double>(rng() % 25);  // 4..28
    const int kappa = expect_matches(geometric(rng, n, degree), trial);
    ++seen[static_cast<std::size_t>(std::min(kappa, 15))];
  }
  // Disconnected, cut vertices and higher connectivities all occur.
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[1], 0);
  EXPECT_GT(seen[2] + seen[3], 0);
  int high = 0;
  for (int k = 4; k < 16; ++k) high += seen[static_cast<std::size_t>(k)];
  EXPECT_GT(high, 0);
}

TEST(FastConnectivity, MatchesBoostOnPlantedCuts) {
  std::mt19937 rng(77);
  int below_min_degree = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const int half = 8 + static_cast<int>(rng() % 30);
    const int gates = static_cast<int>(rng() % 7);
    const int links = static_cast<int>(rng() % 7);
    const CommGraph g = two_clusters(rng, half, gates, links);
    const int kappa = expect_matches(g, trial);
    int delta = g.size();
    for (int v = 0; v < g.size(); ++v) delta = std::min(delta, g.degree(v));
    if (kappa > 1 && kappa < delta) ++below_min_degree;
  }
  EXPECT_GT(below_min_degree, kTrials / 10);
}

TEST(FastConnectivity, MatchesBoostOnDenseRandomGraphs) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < kTrials; ++trial) {
    const int n = 10 + static_cast<int>(rng() % 40);
    expect_matches(gnp(rng, n, 0.1 + 0.85 * u(rng)), trial);
  }
}

TEST(FastConnectivity, MatchesBoostOnSparseGraphs) {
  // Mean degree 3 to 6 and rings with chords: augmenting paths that have to
  // undo long stretches of earlier paths.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 4 * kTrials; ++trial) {
    const int n = 8 + static_cast<int>(rng() % 50);
    if (trial % 2 == 0) {
      expect_matches(gnp(rng, n, (3.0 + 3.0 * u(rng)) / n), trial);
      continue;
    }
    Edges e;
    for (int i = 0; i < n; ++i) e.emplace_back(i, (i + 1) % n);
    const int chords = 1 + static_cast<int>(rng() % static_cast<unsigned>(n));
    for (int c = 0; c < chords; ++c) e.emplace_back(static_cast<int>(rng() % n), static_cast<int>(rng() % n));
    expect_matches(CommGraph(n, e), trial);
  }
}

}  // namespace
}  // namespace swarm::monitor
