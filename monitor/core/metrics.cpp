#include "monitor/core/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace swarm::monitor {
namespace {

std::string fmt_double(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// NaN-aware equality (two missing values are equal).
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

bool same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same(a[i], b[i])) return false;
  }
  return true;
}

std::vector<Point> alive_positions(const std::vector<RobotSample>& robots) {
  std::vector<Point> pts;
  for (const auto& r : robots) {
    if (r.alive) pts.push_back(r.position);
  }
  return pts;
}

bool present(When w, const MeasureSet& m) {
  switch (w) {
    case When::kAlways: return true;
    case When::kTaxis: return m.taxis;
    case When::kSpread: return m.swarm_spread();
    case When::kPerGroup:
    case When::kPerPair: return m.groups > 0;
    case When::kLocalisation: return m.localisation;
  }
  return false;
}

/// A per-group or per-pair name with its group numbers.
std::string with_groups(const char* pattern, int g, int h) {
  std::string out;
  for (const char* c = pattern; *c; ++c) {
    if (c[0] == '{' && (c[1] == 'g' || c[1] == 'h') && c[2] == '}') {
      out += std::to_string(c[1] == 'g' ? g : h);
      c += 2;
    } else {
      out += *c;
    }
  }
  return out;
}

}  // namespace

CommGraph delivered_graph(const std::vector<RobotSample>& robots) {
  std::vector<int> vertex(robots.size(), -1);  // robot index -> alive vertex
  std::vector<int> of_id;                      // robot id -> robot index
  int n = 0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const int id = robots[i].robot;
    if (id >= 0) {
      if (static_cast<std::size_t>(id) >= of_id.size()) of_id.resize(static_cast<std::size_t>(id) + 1, -1);
      of_id[static_cast<std::size_t>(id)] = static_cast<int>(i);
    }
    if (robots[i].alive) vertex[i] = n++;
  }
  std::vector<std::pair<int, int>> edges;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (vertex[i] < 0) continue;
    for (const int sender : robots[i].heard) {
      if (sender < 0 || static_cast<std::size_t>(sender) >= of_id.size()) continue;
      const int j = of_id[static_cast<std::size_t>(sender)];
      if (j < 0 || j == static_cast<int>(i) || vertex[static_cast<std::size_t>(j)] < 0) continue;
      const int a = std::min(vertex[i], vertex[static_cast<std::size_t>(j)]);
      const int b = std::max(vertex[i], vertex[static_cast<std::size_t>(j)]);
      edges.emplace_back(a, b);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return CommGraph(n, edges);
}

std::vector<int> delivered_components(const std::vector<RobotSample>& robots) {
  const auto comps = connected_components(delivered_graph(robots));
  std::vector<int> out(robots.size(), -1);
  std::size_t v = 0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].alive) out[i] = comps.label[v++];
  }
  return out;
}

MeasureSet measures_for(const scenario::Scenario& s) {
  // By name, so that this stays right whatever the enum's order.
  const std::string a = scenario::to_string(s.algorithm);
  MeasureSet m;
  m.taxis = s.beacon.enabled || a == "taxis" || a == "axis";
  m.groups = (a == "concentric" || a == "radial") ? kGroupCount : 0;
  m.localisation = a == "localisation";
  return m;
}

std::vector<Column> metrics_columns(const MeasureSet& m) {
  const auto& table = measure_table();
  std::vector<Column> cols;
  for (std::size_t i = 0; i < table.size();) {
    const When when = table[i].when;
    if (when != When::kPerGroup && when != When::kPerPair) {
      if (present(when, m)) cols.push_back({table[i].name, table[i].integer, &table[i], 0});
      ++i;
      continue;
    }
    // A block of per-group (per-pair) measures: each group's (pair's) columns together.
    std::size_t end = i;
    while (end < table.size() && table[end].when == when) ++end;
    for (int g = 0; g < m.groups; ++g) {
      for (int h = 0; h < (when == When::kPerPair ? m.groups : 1); ++h) {
        if (when == When::kPerPair && g == h) continue;
        const auto index = static_cast<std::size_t>(when == When::kPerPair ? g * m.groups + h : g);
        for (std::size_t k = i; k < end; ++k) {
          cols.push_back({with_groups(table[k].name, g, h), table[k].integer, &table[k], index});
        }
      }
    }
    i = end;
  }
  return cols;
}

std::vector<double> metrics_numbers(const MetricsRow& r, const MeasureSet& m) {
  std::vector<double> v;
  for (const auto& c : metrics_columns(m)) v.push_back(c.measure->value(r, c.index));
  return v;
}

std::string format_metric(double v, bool integer) {
  if (std::isnan(v)) return "";
  if (integer) return std::to_string(std::llround(v));
  return fmt_double(v);
}

std::vector<std::string> metrics_values(const MetricsRow& r, const MeasureSet& m) {
  const auto cols = metrics_columns(m);
  const auto nums = metrics_numbers(r, m);
  std::vector<std::string> out;
  out.reserve(nums.size());
  for (std::size_t i = 0; i < nums.size(); ++i) out.push_back(format_metric(nums[i], cols[i].integer));
  return out;
}

bool TrackerState::operator==(const TrackerState& o) const {
  return declared == o.declared && declared_at == o.declared_at && disconnected_since == o.disconnected_since &&
         last_steps == o.last_steps && last_row_has_odometry == o.last_row_has_odometry &&
         same(start_centroid_y, o.start_centroid_y) && same(mindist_baseline, o.mindist_baseline);
}

MetricsTracker::MetricsTracker(const scenario::Scenario& s, TrackerState restored)
    : s_(s), m_(measures_for(s)), st_(std::move(restored)) {
  const auto pairs = static_cast<std::size_t>(m_.groups * m_.groups);
  if (st_.mindist_baseline.size() != pairs) st_.mindist_baseline.assign(pairs, kNoValue);
}

std::optional<std::int64_t> MetricsTracker::check(std::int64_t step, const std::vector<RobotSample>& robots) {
  if (st_.declared) return std::nullopt;
  const auto pts = alive_positions(robots);
  const CommGraph g(pts, s_.comm_range);
  const bool connected = connected_components(g).count <= 1;
  if (connected) {
    st_.disconnected_since.reset();
    return std::nullopt;
  }
  if (!st_.disconnected_since) st_.disconnected_since = step;
  // Disconnected for longer than the coherence constant: the swarm has split for good.
  if (step - *st_.disconnected_since > s_.coherence_steps()) {
    st_.declared = true;
    st_.declared_at = step;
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
  r.coherent = !st_.declared;
  const Connectivity kappa_lambda = connectivity(g);
  r.edge_connectivity = kappa_lambda.edge;
  r.vertex_connectivity = kappa_lambda.vertex;
  std::vector<Point> largest;
  for (int v : comps.largest) largest.push_back(pts[static_cast<std::size_t>(v)]);
  r.area = union_area(largest, s_.comm_range);
  r.area_per_robot = largest.empty() ? 0.0 : r.area / static_cast<double>(largest.size());
  for (int v = 0; v < g.size(); ++v) {
    // a(k) and l(k) depend on the degree alone: compute each once per run.
    const int k = g.degree(v);
    if (static_cast<int>(bound_cache_.size()) <= k) bound_cache_.resize(static_cast<std::size_t>(k) + 1, {-1.0, -1.0});
    auto& [up, lo] = bound_cache_[static_cast<std::size_t>(k)];
    if (up < 0) {
      up = area_upper_contribution(k, s_.comm_range);
      lo = area_packed_contribution(k, s_.comm_range, s_.ir_range);
    }
    r.area_upper += up;
    r.area_packed += lo;
  }
  const Point c = centroid(pts);
  r.centroid_x = c.x();
  r.centroid_y = c.y();
  r.beacon_distance = (c - Point{s_.beacon.x, s_.beacon.y}).norm();
  r.axial_ratio = axial_ratio(pts);

  // Odometry shares over the robot-steps since the previous row.
  auto& last = st_.last_steps;
  if (last.size() != robots.size() * 4) last.assign(robots.size() * 4, 0);
  double d[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < robots.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      const auto now = robots[i].steps[k];
      auto& prev = last[i * 4 + static_cast<std::size_t>(k)];
      d[k] += static_cast<double>(now - prev);
      prev = now;
    }
  }
  const double total = d[0] + d[1] + d[2] + d[3];
  st_.last_row_has_odometry = total > 0;
  if (total > 0) {
    r.forward = d[0] / total;
    r.turn = d[1] / total;
    r.reverse = d[2] / total;
    r.stop = d[3] / total;
  }
  const CommGraph delivered = delivered_graph(robots);
  r.delivered_components = connected_components(delivered).count;
  r.delivered_edge_connectivity = edge_connectivity(delivered);
  optional_measures(r, robots, c);
  return r;
}

void MetricsTracker::optional_measures(MetricsRow& r, const std::vector<RobotSample>& robots, const Point& c) {
  if (m_.taxis && r.alive > 0) {
    if (std::isnan(st_.start_centroid_y)) st_.start_centroid_y = c.y();
    r.progress = c.y() - st_.start_centroid_y;
  }
  if (m_.swarm_spread()) {
    const auto pts = alive_positions(robots);
    const auto spread = distance_spread(pts, c);
    r.swarm_distance = spread.mean;
    r.swarm_distance_sd = spread.sd;
  }
  if (m_.groups > 0) {
    const auto groups = static_cast<std::size_t>(m_.groups);
    std::vector<std::vector<Point>> members(groups);
    for (const auto& s : robots) {
      if (s.alive && s.group >= 0 && s.group < m_.groups) members[static_cast<std::size_t>(s.group)].push_back(s.position);
    }
    r.group_distance.assign(groups, kNoValue);
    r.group_distance_sd.assign(groups, kNoValue);
    r.mindist.assign(groups * groups, kNoValue);
    for (std::size_t g = 0; g < groups; ++g) {
      const auto spread = distance_spread(members[g], c);
      r.group_distance[g] = spread.mean;
      r.group_distance_sd[g] = spread.sd;
      for (std::size_t h = 0; h < groups; ++h) {
        if (g == h) continue;
        const double d = mean_min_distance(members[g], members[h]);
        r.mindist[g * groups + h] = d;
        // The baseline is the value while the groups are still mixed: the first one there is.
        if (std::isnan(st_.mindist_baseline[g * groups + h])) st_.mindist_baseline[g * groups + h] = d;
      }
    }
    r.mindist_baseline = st_.mindist_baseline;
  }
  if (m_.localisation && r.alive > 0) {
    std::vector<Point> insiders, outsiders;
    for (const auto& s : robots) {
      if (!s.alive) continue;
      if (s.insider) insiders.push_back(s.position);
      if (s.outsider) outsiders.push_back(s.position);
    }
    const double n = static_cast<double>(r.alive);
    r.insider_share = static_cast<double>(insiders.size()) / n;
    r.outsider_share = static_cast<double>(outsiders.size()) / n;
    const auto in = distance_spread(insiders, c);
    const auto out = distance_spread(outsiders, c);
    r.insider_distance = in.mean;
    r.insider_distance_sd = in.sd;
    r.outsider_distance = out.mean;
    r.outsider_distance_sd = out.sd;
  }
}

std::map<std::string, double> RunMeans::zero_sums() {
  std::map<std::string, double> sums;
  for (const auto& m : measure_table()) {
    if (m.mean == Mean::kEveryRow || m.mean == Mean::kOdometryRows) sums[m.name] = 0.0;
  }
  return sums;
}

void RunMeans::add(const MetricsRow& r, bool has_odometry, const MeasureSet& m) {
  ++rows;
  if (has_odometry) ++odometry_rows;
  const auto cols = metrics_columns(m);
  std::vector<std::size_t> extra;  // the columns averaged where they have a value
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (cols[i].measure->mean == Mean::kRowsWithValue) extra.push_back(i);
  }
  if (extra_names.size() != extra.size()) {
    extra_names.clear();
    for (std::size_t i : extra) extra_names.push_back(cols[i].name);
    extra_sum.assign(extra.size(), 0.0);
    extra_count.assign(extra.size(), 0);
  }
  std::size_t k = 0;
  for (const auto& c : cols) {
    const Mean mean = c.measure->mean;
    if (mean == Mean::kNone || (mean == Mean::kOdometryRows && !has_odometry)) continue;
    const double v = c.measure->value(r, c.index);
    if (mean != Mean::kRowsWithValue) {
      value[c.name] += v;
      continue;
    }
    if (!std::isnan(v)) {
      extra_sum[k] += v;
      ++extra_count[k];
    }
    ++k;
  }
}

void RunMeans::finish() {
  for (std::size_t i = 0; i < extra_sum.size(); ++i) {
    extra_sum[i] = extra_count[i] > 0 ? extra_sum[i] / extra_count[i] : kNoValue;
  }
  for (const auto& m : measure_table()) {
    const int n = m.mean == Mean::kEveryRow ? rows : m.mean == Mean::kOdometryRows ? odometry_rows : 0;
    if (n > 0) value[m.name] /= n;
  }
}

}  // namespace swarm::monitor
