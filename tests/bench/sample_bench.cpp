// Timing of everything the monitor computes for one sample (MetricsTracker's
// check() and row(), as monitor_node calls them per snapshot), and of each
// measure on its own, on random connected swarms of 100, 300 and 1,000 robots
// at a beta swarm's density (R = 40, mean degree about 12). Set
// SWARM_BENCH_POSES=run/poses.csv to time the last sample of a real run too.
// Reports medians of thread CPU time over repetitions; run with build/bin/sample_bench.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "monitor/core/geometry.hpp"
#include "monitor/core/metrics.hpp"
#include "scenario/scenario.hpp"

namespace swarm::monitor {
namespace {

constexpr double kRange = 40.0;

std::vector<Point> random_connected(int n, double mean_degree, std::mt19937& rng) {
  // Uniform in a disc whose radius gives about `mean_degree` neighbours inside.
  const double disc = kRange * std::sqrt(static_cast<double>(n) / mean_degree);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (;;) {
    std::vector<Point> pts;
    for (int i = 0; i < n; ++i) {
      const double r = disc * std::sqrt(u(rng));
      const double t = 2.0 * std::numbers::pi * u(rng);
      pts.emplace_back(r * std::cos(t), r * std::sin(t));
    }
    if (connected_components(CommGraph(pts, kRange)).count == 1) return pts;
  }
}

/// The poses of the last step in a run's poses.csv (columns step, robot, x, y, ...).
std::vector<Point> last_poses(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<Point> pts;
  long last_step = -1;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string step, robot, x, y;
    std::getline(fields, step, ',');
    std::getline(fields, robot, ',');
    std::getline(fields, x, ',');
    std::getline(fields, y, ',');
    if (std::stol(step) != last_step) pts.clear();
    last_step = std::stol(step);
    pts.emplace_back(std::stod(x), std::stod(y));
  }
  return pts;
}

std::vector<RobotSample> samples_of(const std::vector<Point>& pts) {
  std::vector<RobotSample> robots(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    robots[i].robot = static_cast<int>(i);
    robots[i].position = pts[i];
    robots[i].steps[0] = 1000 * (i + 1);
  }
  return robots;
}

/// This thread's CPU time in ms: what one sample costs, whatever else the
/// (shared, 2-core) machine is running; on an idle core it is the wall time.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

template <class F>
double median_ms(int repetitions, F&& f) {
  std::vector<double> ms;
  for (int i = 0; i < repetitions; ++i) {
    const double t0 = cpu_ms();
    f();
    ms.push_back(cpu_ms() - t0);
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

struct Times {
  double graph, components, edge, vertex, area, bounds, sample;
};

/// Median times of one configuration; `sample` is check() + row() on a tracker
/// whose a(k), l(k) cache is already warm (as from the second sample of a run).
Times time_config(const std::vector<Point>& pts, int repetitions) {
  const auto s = scenario::load_text("comm_range: 40\nir_range: 8\n", "sample_bench");
  const auto robots = samples_of(pts);
  const CommGraph g(pts, kRange);
  volatile double sink = 0.0;
  Times t{};
  t.graph = median_ms(repetitions, [&] { sink = CommGraph(pts, kRange).edge_count(); });
  t.components = median_ms(repetitions, [&] { sink = connected_components(g).count; });
  t.edge = median_ms(repetitions, [&] { sink = edge_connectivity(g); });
  t.vertex = median_ms(repetitions, [&] { sink = vertex_connectivity(g); });
  t.area = median_ms(repetitions, [&] { sink = union_area(pts, kRange); });
  MetricsTracker tracker(s);
  (void)tracker.row(0, robots);  // fills the a(k), l(k) cache
  std::int64_t step = 0;
  t.sample = median_ms(repetitions, [&] {
    step += 1000;
    (void)tracker.check(step, robots);
    sink = tracker.row(step, robots).area;
  });
  // What a run's first sample adds: a(k) and l(k) for each degree present.
  std::vector<int> degrees;
  for (int v = 0; v < g.size(); ++v) degrees.push_back(g.degree(v));
  std::sort(degrees.begin(), degrees.end());
  degrees.erase(std::unique(degrees.begin(), degrees.end()), degrees.end());
  t.bounds = median_ms(1, [&] {
    for (int k : degrees) sink = area_upper_contribution(k, kRange) + area_packed_contribution(k, kRange, 8.0);
  });
  (void)sink;
  return t;
}

void report(const std::string& name, const std::vector<Point>& pts, const Times& t) {
  const CommGraph g(pts, kRange);
  int delta = g.size();
  for (int v = 0; v < g.size(); ++v) delta = std::min(delta, g.degree(v));
  std::printf(
      "%-22s n=%4d edges=%5d min_degree=%2d kappa=%2d lambda=%2d | graph %7.2f  components %6.2f  "
      "edge_conn %8.2f  vertex_conn %8.2f  area %7.2f  bounds(first sample) %7.2f  | sample %8.2f ms\n",
      name.c_str(), g.size(), g.edge_count(), delta, vertex_connectivity(g), edge_connectivity(g), t.graph,
      t.components, t.edge, t.vertex, t.area, t.bounds, t.sample);
  std::fflush(stdout);
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Medians over `configs` random swarms of `robots`; returns the median sample time.
double bench(int robots, int configs, int repetitions, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<double> sample;
  for (int c = 0; c < configs; ++c) {
    const auto pts = random_connected(robots, 12.0, rng);
    const Times t = time_config(pts, repetitions);
    report("random#" + std::to_string(c), pts, t);
    sample.push_back(t.sample);
  }
  const double m = median_of(sample);
  std::printf("%d robots: median sample %.2f ms\n\n", robots, m);
  return m;
}

TEST(Sample, HundredRobots) { EXPECT_LT(bench(100, 5, 9, 100), 100.0); }
TEST(Sample, ThreeHundredRobots) { EXPECT_LT(bench(300, 5, 5, 300), 100.0); }
TEST(Sample, ThousandRobots) { EXPECT_LT(bench(1000, 5, 3, 1000), 100.0); }

TEST(Sample, RealRun) {
  const char* path = std::getenv("SWARM_BENCH_POSES");
  if (path == nullptr) GTEST_SKIP() << "set SWARM_BENCH_POSES to a run's poses.csv";
  const auto pts = last_poses(path);
  const Times t = time_config(pts, 3);
  report(path, pts, t);
  EXPECT_LT(t.sample, 100.0);
}

}  // namespace
}  // namespace swarm::monitor
