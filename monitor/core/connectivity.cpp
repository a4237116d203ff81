// Edge and vertex connectivity of the communication graph (monitor/README.md "The measures"):
// unit-capacity augmenting paths, each flow counted only up to the best cut
// found so far, after a linear-time check for bridges and cut vertices.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "monitor/core/geometry.hpp"

namespace swarm::monitor {

namespace {

int min_degree(const CommGraph& g) {
  int delta = g.size();
  for (int v = 0; v < g.size(); ++v) delta = std::min(delta, g.degree(v));
  return delta;
}

int min_degree_vertex(const CommGraph& g) {
  int v = 0;
  for (int u = 1; u < g.size(); ++u) {
    if (g.degree(u) < g.degree(v)) v = u;
  }
  return v;
}

/// Whether a connected g has a cut vertex, and whether it has a bridge
/// (iterative Hopcroft-Tarjan low points from vertex 0).
struct CutElements {
  bool cut_vertex = false;
  bool bridge = false;
};

CutElements cut_elements(const CommGraph& g) {
  const int n = g.size();
  std::vector<int> order(static_cast<std::size_t>(n), -1), low(static_cast<std::size_t>(n), 0);
  std::vector<int> parent(static_cast<std::size_t>(n), -1);
  std::vector<std::pair<int, std::size_t>> stack;  // vertex, next neighbour index
  CutElements found;
  int clock = 0;
  int root_children = 0;
  order[0] = low[0] = clock++;
  stack.emplace_back(0, 0);
  while (!stack.empty()) {
    auto& [v, next] = stack.back();
    const auto& nb = g.neighbours(v);
    if (next < nb.size()) {
      const int w = nb[next++];
      if (order[w] < 0) {
        parent[w] = v;
        order[w] = low[w] = clock++;
        if (v == 0) ++root_children;
        stack.emplace_back(w, 0);
      } else if (w != parent[v]) {
        low[v] = std::min(low[v], order[w]);
      }
      continue;
    }
    const int child = v;
    stack.pop_back();
    const int p = parent[child];
    if (p < 0) continue;
    low[p] = std::min(low[p], low[child]);
    if (low[child] > order[p]) found.bridge = true;
    if (p != 0 && low[child] >= order[p]) found.cut_vertex = true;
  }
  if (root_children > 1) found.cut_vertex = true;
  return found;
}

/// Visited marks for repeated searches: one counter per node, cleared in O(1)
/// by starting a new round.
class Marks {
 public:
  explicit Marks(std::size_t nodes) : round_of_(nodes, 0) {}
  void new_round() {
    if (++round_ == 0) {
      std::fill(round_of_.begin(), round_of_.end(), 0);
      round_ = 1;
    }
  }
  bool has(int node) const { return round_of_[node] == round_; }
  void set(int node) { round_of_[node] = round_; }

 private:
  std::vector<unsigned> round_of_;
  unsigned round_ = 0;
};

/// Internally vertex-disjoint paths on the split network of g, kept implicit:
/// vertex v is v_in -> v_out (capacity 1), an edge {u, w} is u_out -> w_in and
/// w_out -> u_in (unbounded). A flow of unit paths is held as each inner
/// vertex's predecessor and successor on its path (-1: on none).
class VertexPaths {
 public:
  explicit VertexPaths(const CommGraph& g)
      : g_(g),
        prev_(static_cast<std::size_t>(g.size()), -1),
        next_(static_cast<std::size_t>(g.size()), -1),
        parent_(2 * static_cast<std::size_t>(g.size()), -1),
        seen_(2 * static_cast<std::size_t>(g.size())) {}

  /// min(limit, number of internally vertex-disjoint s-t paths); s, t not adjacent.
  int count(int s, int t, int limit) {
    int flow = 0;
    while (flow < limit && augment(s, t)) ++flow;
    for (int v : touched_) prev_[v] = next_[v] = -1;
    touched_.clear();
    return flow;
  }

 private:
  static int in(int v) { return 2 * v; }
  static int out(int v) { return 2 * v + 1; }

  bool visit(int node, int from) {
    if (seen_.has(node)) return false;
    seen_.set(node);
    parent_[node] = from;
    queue_.push_back(node);
    return true;
  }

  void mark(int node) {
    seen_.set(node);
    parent_[node] = -1;
  }

  /// One shortest augmenting path from s_out to t_in, applied; false if none.
  bool augment(int s, int t) {
    seen_.new_round();
    queue_.clear();
    mark(in(s));
    mark(out(t));
    visit(out(s), -1);
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      const int node = queue_[head];
      const int v = node / 2;
      if (node == out(v)) {
        for (int w : g_.neighbours(v)) {
          if (visit(in(w), node) && w == t) {
            apply(s, t);
            return true;
          }
        }
        if (prev_[v] >= 0) visit(in(v), node);  // undo v's inner arc
      } else if (prev_[v] < 0) {
        visit(out(v), node);  // v is free: through it
      } else {
        visit(out(prev_[v]), node);  // undo the arc into v
      }
    }
    return false;
  }

  /// Applies the path found by augment(), walking back from t_in.
  void apply(int s, int t) {
    for (int node = in(t); parent_[node] >= 0; node = parent_[node]) {
      const int from = parent_[node];
      const int a = from / 2;
      const int b = node / 2;
      if (a == b) continue;  // an inner arc: held by the edge arcs around it
      if (from == out(a)) {  // edge arc a_out -> b_in: a now feeds b
        if (a != s) next_[a] = b;
        if (b != t) prev_[b] = a;
        touched_.push_back(a);
        touched_.push_back(b);
      } else {  // a_in back to b_out, against the edge arc b_out -> a_in: b no longer feeds a
        if (next_[b] == a) next_[b] = -1;
        if (prev_[a] == b) prev_[a] = -1;
      }
    }
  }

  const CommGraph& g_;
  std::vector<int> prev_, next_;
  std::vector<int> parent_;
  Marks seen_;
  std::vector<int> queue_;
  std::vector<int> touched_;
};

/// Edge-disjoint paths in g: an undirected edge carries flow -1, 0 or 1 in the
/// direction of each of its two arcs (CSR order of the neighbour lists).
class EdgePaths {
 public:
  explicit EdgePaths(const CommGraph& g)
      : g_(g), first_(static_cast<std::size_t>(g.size()) + 1, 0), seen_(static_cast<std::size_t>(g.size())) {
    for (int v = 0; v < g.size(); ++v) first_[v + 1] = first_[v] + g.degree(v);
    twin_.resize(static_cast<std::size_t>(first_.back()));
    for (int v = 0; v < g.size(); ++v) {
      const auto& nb = g.neighbours(v);
      for (std::size_t i = 0; i < nb.size(); ++i) {
        const auto& back = g.neighbours(nb[i]);
        const auto j = std::lower_bound(back.begin(), back.end(), v) - back.begin();
        twin_[first_[v] + static_cast<int>(i)] = first_[nb[i]] + static_cast<int>(j);
      }
    }
    flow_.assign(twin_.size(), 0);
    arc_to_.assign(static_cast<std::size_t>(g.size()), -1);
    from_.assign(static_cast<std::size_t>(g.size()), -1);
  }

  /// min(limit, number of edge-disjoint s-t paths), s != t.
  int count(int s, int t, int limit) {
    int flow = 0;
    while (flow < limit && augment(s, t)) ++flow;
    for (int arc : touched_) flow_[arc] = 0;
    touched_.clear();
    return flow;
  }

 private:
  bool augment(int s, int t) {
    seen_.new_round();
    queue_.assign(1, s);
    seen_.set(s);
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      const int v = queue_[head];
      const auto& nb = g_.neighbours(v);
      for (std::size_t i = 0; i < nb.size(); ++i) {
        const int arc = first_[v] + static_cast<int>(i);
        const int w = nb[i];
        if (seen_.has(w) || flow_[arc] > 0) continue;
        seen_.set(w);
        arc_to_[w] = arc;
        from_[w] = v;
        if (w == t) {
          apply(s, t);
          return true;
        }
        queue_.push_back(w);
      }
    }
    return false;
  }

  void apply(int s, int t) {
    for (int v = t; v != s;) {
      const int arc = arc_to_[v];
      ++flow_[arc];
      --flow_[twin_[arc]];
      touched_.push_back(arc);
      touched_.push_back(twin_[arc]);
      v = from_[v];
    }
  }

  const CommGraph& g_;
  std::vector<int> first_;  // arcs of v: first_[v] .. first_[v+1]-1
  std::vector<int> twin_;
  std::vector<std::int8_t> flow_;
  std::vector<int> arc_to_, from_;  // BFS: the arc into each vertex, and its tail
  Marks seen_;
  std::vector<int> queue_;
  std::vector<int> touched_;
};

/// The vertices X known to be joined to a source by at least `best` disjoint
/// paths (vertex-disjoint, or edge-disjoint), `best` only ever decreasing. A
/// vertex t with `best` neighbours in X joins X with no flow: a cut S smaller
/// than best between the source and t leaves every member of X outside S on
/// the source's side and t's neighbours outside S on t's side, so S holds every
/// edge (or vertex) between t and X.
class Certified {
 public:
  explicit Certified(const CommGraph& g)
      : g_(g), in_(static_cast<std::size_t>(g.size()), 0), count_(static_cast<std::size_t>(g.size()), 0) {}


  /// x joins X, and every vertex that it brings to `best` neighbours in X, in turn.
  void add(int x, int best) {
    if (in_[x]) return;
    in_[x] = 1;
    stack_.push_back(x);
    while (!stack_.empty()) {
      const int y = stack_.back();
      stack_.pop_back();
      for (int w : g_.neighbours(y)) {
        if (!in_[w] && ++count_[w] >= best) {
          in_[w] = 1;
          stack_.push_back(w);
        }
      }
    }
  }

  /// After best decreased: the vertices that now have enough neighbours in X.
  void lowered(int best) {
    for (int v = 0; v < g_.size(); ++v) {
      if (!in_[v] && count_[v] >= best) add(v, best);
    }
  }

  /// The vertex outside X, among those `wanted`, with most neighbours in X
  /// (lowest index on ties); -1 when there is none.
  template <class Wanted>
  int next(Wanted&& wanted) const {
    int best_v = -1;
    for (int v = 0; v < g_.size(); ++v) {
      if (!in_[v] && wanted(v) && (best_v < 0 || count_[v] > count_[best_v])) best_v = v;
    }
    return best_v;
  }

 private:
  const CommGraph& g_;
  std::vector<char> in_;
  std::vector<int> count_;  // neighbours in X, for the vertices outside it
  std::vector<int> stack_;
};

/// Runs flows from `source` to the vertices of X's complement that `wanted`
/// accepts, until every one of them is in X or best <= lower; returns best.
/// `flow(t, limit)` counts disjoint source-t paths up to limit.
template <class Wanted, class Flow>
int certify_all(Certified& x, int best, int lower, Wanted&& wanted, Flow&& flow) {
  while (best > lower) {
    const int t = x.next(wanted);
    if (t < 0) break;
    const int f = flow(t, best);
    const bool lowered = f < best;
    best = std::min(best, f);
    x.add(t, best);
    if (lowered) x.lowered(best);
  }
  return best;
}

/// kappa of a connected, non-complete g without cut vertex: at least 2, at
/// most the minimum degree (Esfahanian-Hakimi, every flow cut off at the best
/// value so far).
int vertex_connectivity_from(const CommGraph& g, int lower) {
  int best = min_degree(g);
  if (best <= lower) return best;
  // Take a vertex v of minimum degree. If some minimum separator S misses v,
  // S separates v from a vertex not adjacent to it; if every one holds v, S
  // (being minimal) leaves neighbours of v in two of its components, and those
  // two are not adjacent. So the local connectivities from v to its
  // non-neighbours and between non-adjacent pairs of its neighbours include kappa.
  const int v = min_degree_vertex(g);
  VertexPaths paths(g);
  Certified x(g);  // v's neighbours cannot be cut from v
  x.add(v, best);
  for (int w : g.neighbours(v)) x.add(w, best);
  best = certify_all(x, best, lower, [](int) { return true; },
                     [&](int t, int limit) { return paths.count(v, t, limit); });
  const auto& nb = g.neighbours(v);
  for (std::size_t a = 0; a < nb.size() && best > lower; ++a) {
    for (std::size_t b = a + 1; b < nb.size() && best > lower; ++b) {
      if (g.adjacent(nb[a], nb[b])) continue;
      best = std::min(best, paths.count(nb[a], nb[b], best));
    }
  }
  return best;
}

/// lambda of a connected g known to be at least `lower`: the minimum degree, or
/// a smaller cut, which then has a vertex of any dominating set on each side
/// (each side has more than delta vertices, one of them with no cut edge).
int edge_connectivity_from(const CommGraph& g, int lower) {
  int best = min_degree(g);
  if (best <= lower) return best;
  const int p = min_degree_vertex(g);
  std::vector<char> dominated(static_cast<std::size_t>(g.size()), 0);
  std::vector<char> in_set(static_cast<std::size_t>(g.size()), 0);
  auto dominate = [&](int v) {
    in_set[v] = 1;
    dominated[v] = 1;
    for (int w : g.neighbours(v)) dominated[w] = 1;
  };
  dominate(p);
  for (int v = 0; v < g.size(); ++v) {
    if (!dominated[v]) dominate(v);
  }
  EdgePaths paths(g);
  Certified x(g);
  x.add(p, best);
  return certify_all(x, best, lower, [&](int v) { return in_set[v] != 0; },
                     [&](int t, int limit) { return paths.count(p, t, limit); });
}

bool is_connected(const CommGraph& g) { return connected_components(g).count == 1; }

bool is_complete(const CommGraph& g) {
  const auto n = static_cast<long>(g.size());
  return static_cast<long>(g.edge_count()) == n * (n - 1) / 2;
}

}  // namespace

Connectivity connectivity(const CommGraph& g) {
  const int n = g.size();
  if (n < 2 || !is_connected(g)) return {0, 0};
  if (is_complete(g)) return {n - 1, n - 1};
  const CutElements cuts = cut_elements(g);
  const int kappa = cuts.cut_vertex ? 1 : vertex_connectivity_from(g, 2);
  const int lambda = cuts.bridge ? 1 : edge_connectivity_from(g, std::max(kappa, 2));
  return {lambda, kappa};
}

// kappa is the cheaper of the two and bounds lambda from below (often settling it).
int edge_connectivity(const CommGraph& g) { return connectivity(g).edge; }

int vertex_connectivity(const CommGraph& g) {
  const int n = g.size();
  if (n < 2 || !is_connected(g)) return 0;
  if (is_complete(g)) return n - 1;
  if (cut_elements(g).cut_vertex) return 1;
  return vertex_connectivity_from(g, 2);
}

}  // namespace swarm::monitor
