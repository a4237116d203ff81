// Timing of the measures on a 100-robot random connected configuration
// (R = 40, points uniform in a disc of radius 80). Reports medians; the only
// assertion is a generous upper bound so the test catches pathological slowness.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <vector>

#include "monitor/core/geometry.hpp"

namespace swarm::monitor {
namespace {

std::vector<Point> random_connected(int n, double range, double disc_radius, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (;;) {
    std::vector<Point> pts;
    for (int i = 0; i < n; ++i) {
      const double r = disc_radius * std::sqrt(u(rng));
      const double t = 2.0 * std::numbers::pi * u(rng);
      pts.emplace_back(r * std::cos(t), r * std::sin(t));
    }
    if (connected_components(CommGraph(pts, range)).count == 1) return pts;
  }
}

template <class F>
double median_ms(int repetitions, F&& f) {
  std::vector<double> ms;
  for (int i = 0; i < repetitions; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

struct Medians {
  double vertex_connectivity_ms;
  double edge_connectivity_ms;
  double union_area_ms;
};

Medians measure(int robots, double disc_radius, unsigned seed, int configs, int repetitions) {
  constexpr double kRange = 40.0;
  std::mt19937 rng(seed);
  volatile int sink_int = 0;
  volatile double sink_double = 0.0;
  std::vector<double> vc_ms, ec_ms, area_ms;
  for (int config = 0; config < configs; ++config) {
    const std::vector<Point> pts = random_connected(robots, kRange, disc_radius, rng);
    const CommGraph g(pts, kRange);
    vc_ms.push_back(median_ms(repetitions, [&] { sink_int = vertex_connectivity(g); }));
    ec_ms.push_back(median_ms(repetitions, [&] { sink_int = edge_connectivity(g); }));
    area_ms.push_back(median_ms(repetitions, [&] { sink_double = union_area(pts, kRange); }));
    std::cout << robots << " robots in r=" << disc_radius << ", config " << config << ": edges "
              << g.edge_count() << ", kappa " << vertex_connectivity(g) << ", lambda "
              << edge_connectivity(g) << ", area " << union_area(pts, kRange)
              << " | vertex_connectivity " << vc_ms.back() << " ms, edge_connectivity "
              << ec_ms.back() << " ms, union_area " << area_ms.back() << " ms\n";
  }
  (void)sink_int;
  (void)sink_double;
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const Medians m{median(vc_ms), median(ec_ms), median(area_ms)};
  std::cout << robots << " robots in r=" << disc_radius
            << " median: vertex_connectivity " << m.vertex_connectivity_ms
            << " ms, edge_connectivity " << m.edge_connectivity_ms << " ms, union_area "
            << m.union_area_ms << " ms\n";
  return m;
}

TEST(Timing, HundredRobots) {
  const Medians m = measure(100, 80.0, 42, 5, 7);
  RecordProperty("vertex_connectivity_ms", std::to_string(m.vertex_connectivity_ms));
  RecordProperty("union_area_ms", std::to_string(m.union_area_ms));
  EXPECT_LT(m.vertex_connectivity_ms, 2000.0);
  EXPECT_LT(m.union_area_ms, 2000.0);
}

TEST(Timing, TwoHundredRobots) {
  // Same density as the 100-robot case (a twice-as-dense 200-robot swarm,
  // disc radius 80, takes about 0.6 s per vertex_connectivity call).
  const Medians m = measure(200, 80.0 * std::sqrt(2.0), 43, 3, 3);
  EXPECT_LT(m.vertex_connectivity_ms, 5000.0);
}

}  // namespace
}  // namespace swarm::monitor
