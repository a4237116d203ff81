// Integration evidence for the algorithm family (robot_agent/README.md "The algorithms" and "What the thesis found"): the real
// launcher, real processes over real DDS, lockstep, short runs. Each test
// prints the figures it measured.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "harness.hpp"

namespace swarm::test {
namespace {

std::string scenario_file(const std::string& name) { return std::string(SWARM_SCENARIOS_DIR) + "/" + name; }

/// One row of poses.csv, the columns these tests read.
struct PoseRow {
  double x = 0.0, y = 0.0;
  bool red = false, insider = false, outsider = false, alive = true;
};

/// poses.csv by sample step.
std::map<std::int64_t, std::vector<PoseRow>> poses_by_step(const std::string& dir) {
  const Csv csv = read_csv(dir + "/poses.csv");
  const int step = csv.column("step"), x = csv.column("x"), y = csv.column("y"), red = csv.column("red"),
            ins = csv.column("insider"), outs = csv.column("outsider"), alive = csv.column("alive");
  EXPECT_GE(std::min({step, x, y, red, ins, outs, alive}), 0) << "poses.csv lacks a column";
  std::map<std::int64_t, std::vector<PoseRow>> out;
  if (std::min({step, x, y, red, ins, outs, alive}) < 0) return out;
  for (const auto& row : csv.rows) {
    auto f = [&](int c) { return row[static_cast<std::size_t>(c)]; };
    PoseRow p;
    p.x = std::stod(f(x));
    p.y = std::stod(f(y));
    p.red = f(red) == "1";
    p.insider = f(ins) == "1";
    p.outsider = f(outs) == "1";
    p.alive = f(alive) == "1";
    out[std::stoll(f(step))].push_back(p);
  }
  return out;
}

/// The robots of the largest connected component (edges within `range`).
/// A robot that lost the swarm travels straight on for ever and would drag
/// the all-robot centroid and axial ratio of metrics.csv by hundreds of units;
/// the thesis counts only connected swarms (ch. 5.3.2, 6.2.3).
std::vector<PoseRow> largest_component(const std::vector<PoseRow>& robots, double range) {
  const std::size_t n = robots.size();
  std::vector<int> comp(n, -1);
  std::vector<std::size_t> best;
  for (std::size_t s = 0; s < n; ++s) {
    if (comp[s] >= 0 || !robots[s].alive) continue;
    std::vector<std::size_t> members{s}, stack{s};
    comp[s] = static_cast<int>(s);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      for (std::size_t j = 0; j < n; ++j) {
        if (comp[j] >= 0 || !robots[j].alive) continue;
        if (std::hypot(robots[i].x - robots[j].x, robots[i].y - robots[j].y) <= range) {
          comp[j] = static_cast<int>(s);
          members.push_back(j);
          stack.push_back(j);
        }
      }
    }
    if (members.size() > best.size()) best = members;
  }
  std::vector<PoseRow> out;
  for (std::size_t i : best) out.push_back(robots[i]);
  return out;
}

double largest_component_centroid_y(const std::vector<PoseRow>& robots, double range) {
  const auto c = largest_component(robots, range);
  double y = 0.0;
  for (const auto& r : c) y += r.y;
  return c.empty() ? 0.0 : y / static_cast<double>(c.size());
}

/// The monitor's axial ratio (monitor/README.md "The measures") of the largest component: squared
/// distances to the horizontal line through its centroid over those to the vertical.
double largest_component_axial_ratio(const std::vector<PoseRow>& robots, double range) {
  const auto c = largest_component(robots, range);
  double cx = 0.0, cy = 0.0;
  for (const auto& r : c) {
    cx += r.x;
    cy += r.y;
  }
  cx /= static_cast<double>(c.size());
  cy /= static_cast<double>(c.size());
  double h = 0.0, v = 0.0;
  for (const auto& r : c) {
    h += (r.y - cy) * (r.y - cy);
    v += (r.x - cx) * (r.x - cx);
  }
  return v > 0.0 ? h / v : 1.0;
}

/// Mean largest-component axial ratio over the samples from `from_step` on.
double mean_axial_ratio(const std::string& dir, std::int64_t from_step) {
  double sum = 0.0;
  int n = 0;
  for (const auto& [step, robots] : poses_by_step(dir)) {
    if (step < from_step) continue;
    sum += largest_component_axial_ratio(robots, 40.0);
    ++n;
  }
  EXPECT_GT(n, 0);
  return n > 0 ? sum / n : 0.0;
}

/// Progress toward the beacon (north) of the largest component, first sample to last.
double progress_north(const std::string& dir) {
  const auto poses = poses_by_step(dir);
  if (poses.size() < 2) {
    ADD_FAILURE() << "too few samples in " << dir;
    return 0.0;
  }
  return largest_component_centroid_y(poses.rbegin()->second, 40.0) -
         largest_component_centroid_y(poses.begin()->second, 40.0);
}

/// metrics.csv's centroid_y, last row minus first (all alive robots).
double metrics_progress(const std::string& dir) {
  const Csv m = read_csv(dir + "/metrics.csv");
  const int c = m.column("centroid_y");
  if (c < 0 || m.rows.size() < 2) {
    ADD_FAILURE() << "metrics.csv lacks centroid_y or rows";
    return 0.0;
  }
  return std::stod(m.rows.back()[static_cast<std::size_t>(c)]) - std::stod(m.rows.front()[static_cast<std::size_t>(c)]);
}

/// Localisation measure (monitor/README.md "The measures", thesis ch. 4.5.2): mean distance to the
/// swarm's centroid of insiders, of outsiders and of every robot, averaged
/// over the samples after the first (labels need a completed round). One
/// helper, so that it can later read the monitor's own columns instead.
struct LocalisationDistances {
  double insider = 0.0;
  double outsider = 0.0;
  double swarm = 0.0;
  double insider_share = 0.0;
  double outsider_share = 0.0;
};

LocalisationDistances localisation_distances(const std::string& dir) {
  LocalisationDistances out;
  double n_in = 0, n_out = 0, n_all = 0;
  const auto poses = poses_by_step(dir);
  for (const auto& [step, robots] : poses) {
    if (step == poses.begin()->first) continue;
    double cx = 0.0, cy = 0.0, n = 0.0;
    for (const auto& r : robots) {
      if (!r.alive) continue;
      cx += r.x;
      cy += r.y;
      n += 1.0;
    }
    if (n == 0.0) continue;
    cx /= n;
    cy /= n;
    for (const auto& r : robots) {
      if (!r.alive) continue;
      const double d = std::hypot(r.x - cx, r.y - cy);
      out.swarm += d;
      n_all += 1;
      if (r.insider) {
        out.insider += d;
        n_in += 1;
      }
      if (r.outsider) {
        out.outsider += d;
        n_out += 1;
      }
    }
  }
  if (n_all > 0) {
    out.swarm /= n_all;
    out.insider_share = n_in / n_all;
    out.outsider_share = n_out / n_all;
  }
  if (n_in > 0) out.insider /= n_in;
  if (n_out > 0) out.outsider /= n_out;
  return out;
}

/// Mean of a metrics.csv column over the rows from `from_step` on.
double metrics_mean(const std::string& dir, const std::string& column, std::int64_t from_step) {
  const Csv m = read_csv(dir + "/metrics.csv");
  const int c = m.column(column), s = m.column("step");
  double sum = 0.0;
  int n = 0;
  for (const auto& row : m.rows) {
    if (std::stoll(row[static_cast<std::size_t>(s)]) < from_step) continue;
    sum += std::stod(row[static_cast<std::size_t>(c)]);
    ++n;
  }
  EXPECT_GT(n, 0) << column;
  return n > 0 ? sum / n : 0.0;
}

void run_ok(const std::vector<std::string>& args, const std::string& dir) {
  std::vector<std::string> full = args;
  full.insert(full.end(), {"--out", dir, "--quiet"});
  const auto r = run_swarm(full, 120.0);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(eventually([&] { return processes_with(dir).empty(); }, 10.0)) << "processes of " << dir << " left";
}

// ---------------------------------------------------------------- taxis

/// 20 robots, beta 2 (table 5.6), 200,000 steps, seed 1. Light-sensor noise
/// off: the thesis found taxis insensitive to it (fig. 5.18), and each noisy
/// flip wakes the robot, which doubles the cost of the run.
std::vector<std::string> taxis_args() {
  return {"run", scenario_file("taxis.yaml"), "--steps", "200000", "--seed", "1", "--set", "noise.light=0"};
}

TEST(TaxisRun, TheSwarmMovesTowardTheBeacon) {
  const auto dir = fresh_dir("taxis-beacon");
  run_ok(taxis_args(), dir);
  if (HasFatalFailure()) return;
  const double progress = progress_north(dir);
  std::printf("taxis 20 robots, 200k steps, seed 1: largest-component progress north %+.1f "
              "(metrics.csv centroid_y %+.1f)\n", progress, metrics_progress(dir));
  EXPECT_GT(progress, 10.0) << "the swarm should move toward the beacon";
}

TEST(TaxisRun, WithoutTheBeaconTheSwarmOnlyDrifts) {
  const auto dir = fresh_dir("taxis-no-beacon");
  auto args = taxis_args();
  args.insert(args.end(), {"--set", "beacon.enabled=false"});
  run_ok(args, dir);
  if (HasFatalFailure()) return;
  const double drift = progress_north(dir);
  std::printf("taxis 20 robots, 200k steps, seed 1, no beacon: largest-component drift north %+.1f "
              "(metrics.csv centroid_y %+.1f)\n", drift, metrics_progress(dir));
  EXPECT_LT(std::abs(drift), 10.0) << "no comparable progress without the beacon";
}

TEST(TaxisRun, ALoneRobotIsNotSteeredByTheLight) {
  // A swarm of one (ch. 5.5): it hears nobody, so being lit changes nothing;
  // it goes straight on in whatever direction it started. Headed east, it
  // makes no progress north; its path is the same with the beacon off.
  const std::vector<std::string> common = {"run", scenario_file("taxis.yaml"), "--robots", "1", "--steps", "100000",
                                           "--set", "initial_poses=[[0, 0, 0]]", "--set", "sample_interval=10000"};
  const auto lit = fresh_dir("taxis-lone");
  run_ok(common, lit);
  if (HasFatalFailure()) return;
  auto args = common;
  args.insert(args.end(), {"--set", "beacon.enabled=false"});
  const auto dark = fresh_dir("taxis-lone-dark");
  run_ok(args, dark);
  if (HasFatalFailure()) return;
  const auto a = poses_by_step(lit), b = poses_by_step(dark);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  const auto& end_lit = a.rbegin()->second.at(0);
  const auto& end_dark = b.rbegin()->second.at(0);
  std::printf("lone robot, 100k steps headed east: end (%.1f, %.1f) lit, (%.1f, %.1f) dark; red at the end: %d\n",
              end_lit.x, end_lit.y, end_dark.x, end_dark.y, end_lit.red ? 1 : 0);
  EXPECT_TRUE(end_lit.red) << "nothing occludes a lone robot";
  EXPECT_GT(end_lit.x, 500.0) << "it travelled";
  EXPECT_LT(std::abs(end_lit.y), 5.0) << "no progress toward the beacon";
  EXPECT_NEAR(end_lit.x, end_dark.x, 1e-6);
  EXPECT_NEAR(end_lit.y, end_dark.y, 1e-6);
}

// ---------------------------------------------------------------- localisation

TEST(LocalisationRun, InsidersNearerTheCentroidOutsidersFarther) {
  const auto dir = fresh_dir("localisation");
  run_ok({"run", scenario_file("localisation.yaml"), "--steps", "50000", "--seed", "1"}, dir);
  if (HasFatalFailure()) return;
  const auto d = localisation_distances(dir);
  std::printf("localisation 20 robots, 50k steps: mean distance to the centroid insiders %.1f (%.0f %% of robots), "
              "swarm %.1f, outsiders %.1f (%.0f %%)\n",
              d.insider, 100 * d.insider_share, d.swarm, d.outsider, 100 * d.outsider_share);
  EXPECT_GT(d.insider_share, 0.0);
  EXPECT_GT(d.outsider_share, 0.0);
  EXPECT_LT(d.insider, d.swarm);
  EXPECT_GT(d.outsider, d.swarm);
}

// ---------------------------------------------------------------- axis

/// Runs axis.yaml at speed ratios -10 and +10; returns the mean axial ratio
/// over the second half (as the thesis does, ch. 6.2.2): {largest component,
/// metrics.csv} for each ratio.
struct AxisRatios {
  double vertical = 0.0, horizontal = 0.0;                  // s = -10, s = +10 (largest component)
  double vertical_monitor = 0.0, horizontal_monitor = 0.0;  // metrics.csv axial_ratio (all robots)
};

AxisRatios run_axis(const std::string& name, const std::vector<std::string>& extra, std::int64_t steps) {
  AxisRatios out;
  for (const char* ratio : {"-10", "10"}) {
    const auto dir = fresh_dir(name + ratio);
    std::vector<std::string> args = {"run", scenario_file("axis.yaml"), "--steps", std::to_string(steps),
                                     "--set", std::string("speed_ratio=") + ratio, "--set", "noise.light=0",
                                     "--set", "sample_interval=10000"};
    args.insert(args.end(), extra.begin(), extra.end());
    run_ok(args, dir);
    if (testing::Test::HasFatalFailure()) return out;
    const double lc = mean_axial_ratio(dir, steps / 2), mon = metrics_mean(dir, "axial_ratio", steps / 2);
    if (ratio[0] == '-') {
      out.vertical = lc;
      out.vertical_monitor = mon;
    } else {
      out.horizontal = lc;
      out.horizontal_monitor = mon;
    }
  }
  return out;
}

TEST(AxisRun, NegativeSpeedRatioGivesALargerAxialRatioThanPositive) {
  // The thesis's 20 robots need about 300,000 steps before the axis forms
  // (see the long test below); 10 robots reorganise faster and cost half as
  // much. Light-sensor noise off, as for taxis. Measured at 300k steps, seeds
  // 1, 2, 3: -10 gave 1.98, 1.97, 1.49 and +10 gave 0.91, 1.62, 1.01.
  const auto r = run_axis("axis10-", {"--robots", "10", "--seed", "3"}, 300000);
  if (HasFatalFailure()) return;
  std::printf("axis 10 robots, 300k steps, seed 3: mean axial ratio over the second half %.2f at speed ratio -10, "
              "%.2f at +10 (metrics.csv: %.2f, %.2f)\n",
              r.vertical, r.horizontal, r.vertical_monitor, r.horizontal_monitor);
  EXPECT_GT(r.vertical, r.horizontal);
}

TEST(AxisRunLong, ThesisSettingGivesAVerticalAndAHorizontalAxis) {
  // Table 6.24: 20 robots, beta 2, ratio -10 or 10, 500,000 steps, the mean
  // over the second half. Fig. 6.32: -10 > 1 (vertical), +10 < 1 (horizontal).
  const auto r = run_axis("axis20-", {"--robots", "20", "--seed", "1"}, 500000);
  if (HasFatalFailure()) return;
  std::printf("axis 20 robots, 500k steps, seed 1: mean axial ratio over the second half %.2f at speed ratio -10, "
              "%.2f at +10 (metrics.csv: %.2f, %.2f)\n",
              r.vertical, r.horizontal, r.vertical_monitor, r.horizontal_monitor);
  EXPECT_GT(r.vertical, 1.0);
  EXPECT_LT(r.horizontal, 1.0);
}

// ---------------------------------------------------------------- concentric and radial

/// Mean of a metrics.csv column over the rows from `from_step` on, skipping
/// empty fields (a value that does not exist, e.g. an empty group); `n` is the
/// number of rows with a value.
struct ColumnMean {
  double mean = std::nan("");
  int n = 0;
};

ColumnMean column_mean(const std::string& dir, const std::string& column, std::int64_t from_step) {
  const Csv m = read_csv(dir + "/metrics.csv");
  const int c = m.column(column), s = m.column("step");
  ColumnMean out;
  if (c < 0 || s < 0) {
    ADD_FAILURE() << "metrics.csv of " << dir << " lacks " << column;
    return out;
  }
  double sum = 0.0;
  for (const auto& row : m.rows) {
    if (std::stoll(row[static_cast<std::size_t>(s)]) < from_step) continue;
    const std::string& f = row[static_cast<std::size_t>(c)];
    if (f.empty()) continue;
    sum += std::stod(f);
    ++out.n;
  }
  if (out.n > 0) out.mean = sum / out.n;
  return out;
}

/// concentric.yaml with group_betas [7, 1]: robots with id mod 3 == 0 are
/// group 0 (beta 7), the others group 1 (beta 1); group 2 is empty. Returns
/// the monitor's group distances, mean over the second half of the run.
struct GroupDistances {
  ColumnMean g0, g1, g2;
};

GroupDistances run_concentric_7_1(const std::string& name, std::int64_t steps, int seed, std::int64_t interval) {
  GroupDistances out;
  const auto dir = fresh_dir(name);
  run_ok({"run", scenario_file("concentric.yaml"), "--set", "group_betas=[7, 1]", "--steps", std::to_string(steps),
          "--seed", std::to_string(seed), "--set", "sample_interval=" + std::to_string(interval)},
         dir);
  if (testing::Test::HasFatalFailure()) return out;
  out.g0 = column_mean(dir, "group0_distance", steps / 2);
  out.g1 = column_mean(dir, "group1_distance", steps / 2);
  out.g2 = column_mean(dir, "group2_distance", 0);
  return out;
}

void expect_beta7_group_nearer(const GroupDistances& d) {
  EXPECT_GT(d.g0.n, 0) << "no group0_distance values";
  EXPECT_GT(d.g1.n, 0) << "no group1_distance values";
  EXPECT_LT(d.g0.mean, d.g1.mean) << "the beta-7 group should end nearer the centroid";
  // Two betas give two labels: the monitor keeps group 2's columns, empty.
  EXPECT_EQ(d.g2.n, 0) << "group 2 should be empty with two betas";
}

TEST(ConcentricRun, TheHigherBetaGroupEndsNearerTheCentroid) {
  // Table 6.7's 20 robots, betas (7, 1), cadence 100, 2 % noise; 20,000 steps
  // sampled every 1,000, the mean over the second half. Measured (group 0 at
  // beta 7 vs group 1 at beta 1), seeds 1-8: 10k steps 22.8/36.0, 23.7/36.0,
  // 23.4/32.4, 17.9/39.6, 19.9/37.0, 24.0/34.7, 28.8/34.4, 28.8/35.0; 20k
  // steps 26.1/40.2, 26.2/46.6, 24.3/43.8, 18.1/45.6, 19.2/49.2, 29.4/43.5,
  // 29.6/45.7, 26.1/44.8; 100k steps 28.3/62.4, 23.8/53.8, 23.9/71.0,
  // 36.1/97.7, 22.3/66.0, 26.7/66.6, 46.4/62.4, 39.1/109.9 (beyond ~50k a
  // few beta-1 robots lose the swarm and inflate group 1's mean).
  for (int seed : {1, 2, 3}) {
    SCOPED_TRACE(seed);
    const auto d = run_concentric_7_1("concentric71-" + std::to_string(seed), 20000, seed, 1000);
    if (HasFatalFailure()) return;
    std::printf("concentric [7, 1] 20 robots, 20k steps, seed %d: mean distance to the centroid over the second "
                "half, group 0 (beta 7) %.1f, group 1 (beta 1) %.1f; group 2 values %d\n",
                seed, d.g0.mean, d.g1.mean, d.g2.n);
    expect_beta7_group_nearer(d);
  }
}

TEST(ConcentricRunLong, ThesisSettingTheHigherBetaGroupEndsNearerTheCentroid) {
  // Table 6.7: 20 robots, betas (7, 1), 500,000 steps sampled every 5,000,
  // the mean over the second half. Measured, seeds 1, 2, 3: group 0 464.7,
  // 81.8, 275.2 vs group 1 1200.8, 422.0, 893.2. By then the beta-1 robots
  // have broken the swarm up (largest component down to 7-12 of 20 robots),
  // so these all-robot means are dominated by robots that lost the swarm.
  for (int seed : {1, 2, 3}) {
    SCOPED_TRACE(seed);
    const auto d = run_concentric_7_1("concentric71-long-" + std::to_string(seed), 500000, seed, 5000);
    if (HasFatalFailure()) return;
    std::printf("concentric [7, 1] 20 robots, 500k steps, seed %d: mean distance to the centroid over the second "
                "half, group 0 (beta 7) %.1f, group 1 (beta 1) %.1f; group 2 values %d\n",
                seed, d.g0.mean, d.g1.mean, d.g2.n);
    expect_beta7_group_nearer(d);
  }
}

/// radial_b.yaml (topology B, chain 0 - 1 - 2): the monitor's mindist_0_1,
/// mindist_0_2, mindist_1_2, each the mean over the second half of one run.
struct PairDistances {
  double d01 = 0.0, d02 = 0.0, d12 = 0.0;
};

PairDistances run_radial_b(const std::string& name, std::int64_t steps, int seed, std::int64_t interval) {
  PairDistances out;
  const auto dir = fresh_dir(name);
  run_ok({"run", scenario_file("radial_b.yaml"), "--steps", std::to_string(steps), "--seed", std::to_string(seed),
          "--set", "sample_interval=" + std::to_string(interval)},
         dir);
  if (testing::Test::HasFatalFailure()) return out;
  const auto a = column_mean(dir, "mindist_0_1", steps / 2), b = column_mean(dir, "mindist_0_2", steps / 2),
             c = column_mean(dir, "mindist_1_2", steps / 2);
  EXPECT_GT(std::min({a.n, b.n, c.n}), 0) << "mindist columns without values";
  out.d01 = a.mean;
  out.d02 = b.mean;
  out.d12 = c.mean;
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  if (n == 0) return std::nan("");
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

/// Runs radial topology B for each seed; expects mindist_0_2's median over the
/// seeds above those of mindist_0_1 and mindist_1_2 (the thesis's fig. 6.18
/// shows means over runs; a median, because a run in which a robot loses the
/// swarm sends one pair's mean into the hundreds), and 0-2 the farthest pair
/// in at least `min_runs` of the runs.
void expect_radial_b(const std::string& name, std::int64_t steps, const std::vector<int>& seeds,
                     std::int64_t interval, int min_runs) {
  std::vector<double> d01, d02, d12;
  int farthest = 0;
  for (int seed : seeds) {
    const auto d = run_radial_b(name + std::to_string(seed), steps, seed, interval);
    if (testing::Test::HasFatalFailure()) return;
    std::printf("radial B 20 robots, %lldk steps, seed %d: mean over the second half mindist_0_1 %.1f, "
                "mindist_0_2 %.1f, mindist_1_2 %.1f\n",
                static_cast<long long>(steps / 1000), seed, d.d01, d.d02, d.d12);
    d01.push_back(d.d01);
    d02.push_back(d.d02);
    d12.push_back(d.d12);
    farthest += d.d02 > d.d01 && d.d02 > d.d12;
  }
  const double m01 = median(d01), m02 = median(d02), m12 = median(d12);
  std::printf("radial B, %zu seeds: median mindist_0_1 %.1f, mindist_0_2 %.1f, mindist_1_2 %.1f; 0-2 the farthest "
              "pair in %d runs\n",
              seeds.size(), m01, m02, m12, farthest);
  EXPECT_GT(m02, m01) << "groups 0 and 2 should end farther apart than 0 and 1";
  EXPECT_GT(m02, m12) << "groups 0 and 2 should end farther apart than 1 and 2";
  EXPECT_GE(farthest, min_runs);
}

TEST(RadialRun, TopologyBTheEndsOfTheChainEndFarthestApart) {
  // Topology B, betas own 7 / preferred 3 / other 1, 20 robots; 100,000 steps
  // sampled every 1,000, the mean over the second half. One run does not
  // decide it: measured at 100k, seeds 1-16, (0-1, 0-2, 1-2): 42.7 21.9 28.5
  // (no), 24.3 42.8 32.9, 22.0 31.4 26.2, 21.8 31.7 27.0, 22.6 29.2 23.4,
  // 38.3 20.0 25.5 (no), 19.6 30.8 24.8, 132.7 136.8 21.3 (lost robots),
  // 25.8 24.6 24.3 (no), 23.0 29.4 19.5, 29.6 37.1 25.9, 23.9 32.2 20.4,
  // 22.2 37.6 28.8, 18.2 28.5 22.2, 19.5 33.7 28.8, 21.3 37.1 42.6 (no):
  // 0-2 the farthest pair in 12 of 16; medians 22.8, 31.6, 25.7.
  expect_radial_b("radialB-", 100000, {1, 2, 3, 4}, 1000, 3);
}

TEST(RadialRunLong, ThesisSettingTopologyBTheEndsOfTheChainEndFarthestApart) {
  // The thesis's 500,000 steps sampled every 5,000, seeds 1-4. Measured
  // (0-1, 0-2, 1-2): seed 1 25.6 60.4 33.5, seed 2 34.6 58.1 27.6, seed 3
  // 37.2 35.0 22.6 (no: 0-1 slightly farther), seed 4 32.9 44.3 20.9;
  // medians 33.8, 51.2, 25.1. Seed 6 (not used) gave 31.2 28.2 27.3 (no).
  expect_radial_b("radialB-long-", 500000, {1, 2, 3, 4}, 5000, 3);
}

// ---------------------------------------------------------------- evolution

TEST(EvolutionRun, TranscriptionFactorsTravelTheRadioAndDifferentiateTheRobots) {
  // Every robot has the same genome and starts from the same TFs: only TFs
  // diffusing through the broadcasts can make their betas differ (the example
  // genome of evolution.yaml raises beta where TF7 gathers). Without diffusion
  // every robot stays alike.
  auto betas_at_end = [&](const std::string& name, const std::vector<std::string>& extra) {
    const auto dir = fresh_dir(name);
    std::vector<std::string> args = {"run", scenario_file("evolution.yaml"), "--steps", "20000", "--seed", "1",
                                     "--set", "sample_interval=1000"};
    args.insert(args.end(), extra.begin(), extra.end());
    run_ok(args, dir);
    std::map<std::string, int> count;
    const Csv csv = read_csv(dir + "/poses.csv");
    const int step = csv.column("step"), beta = csv.column("beta");
    EXPECT_GE(beta, 0) << "poses.csv lacks beta";
    if (beta < 0 || csv.rows.empty()) return count;
    const std::string last = csv.rows.back()[static_cast<std::size_t>(step)];
    for (const auto& row : csv.rows) {
      if (row[static_cast<std::size_t>(step)] == last) ++count[row[static_cast<std::size_t>(beta)]];
    }
    return count;
  };
  auto show = [](const std::map<std::string, int>& c) {
    std::string s;
    for (const auto& [b, n] : c) s += " beta " + b + ": " + std::to_string(n);
    return s;
  };
  const auto with = betas_at_end("evolution", {});
  if (HasFatalFailure()) return;
  const auto without = betas_at_end("evolution-no-diffusion", {"--set", "evolution.diffusion_fraction=0"});
  if (HasFatalFailure()) return;
  std::printf("evolution 20 robots, 20k steps: at the end%s; without diffusion%s\n", show(with).c_str(),
              show(without).c_str());
  EXPECT_GE(with.size(), 2u) << "diffusion should differentiate the robots' betas";
  EXPECT_EQ(without.size(), 1u) << "without diffusion every robot stays alike";
}

// ---------------------------------------------------------------- the time contract over the wire

/// Runs `common` twice, waking on events and every step; the records must be equal.
void expect_waking_every_step_changes_nothing(const std::vector<std::string>& common, const std::string& name) {
  const auto a = fresh_dir("wake-events-" + name), b = fresh_dir("wake-every-" + name);
  auto args_b = common;
  args_b.insert(args_b.end(), {"--set", "wake_every_step=true"});
  run_ok(common, a);
  run_ok(args_b, b);
  if (::testing::Test::HasFatalFailure()) return;
  EXPECT_EQ(read_file(a + "/metrics.csv"), read_file(b + "/metrics.csv"));
  EXPECT_EQ(read_file(a + "/poses.csv"), read_file(b + "/poses.csv"));
}

TEST(AlgorithmsWake, WakingOnEventsEqualsWakingEveryStep) {
  // The light wakes (axis: speed follows the light, with 2 % light noise) and
  // the TF payloads (evolution) keep lockstep records identical to waking
  // every agent at every step.
  for (const char* file : {"axis.yaml", "evolution.yaml"}) {
    SCOPED_TRACE(file);
    const std::string name = std::string(file).substr(0, std::string(file).find('.'));
    expect_waking_every_step_changes_nothing({"run", scenario_file(file), "--robots", "10", "--steps", "3000",
                                              "--seed", "5", "--set", "sample_interval=500"},
                                             name);
    if (HasFatalFailure()) return;
  }
}

TEST(AlgorithmsWake, EveryReadingWakingOnEventsEqualsWakingEveryStep) {
  // The readings keys (robot_agent/README.md) under the same contract: the timer
  // counts a message from the step it was sent, whenever the world hands it over.
  const std::vector<std::vector<std::string>> readings = {
      {"readings.timeout_steps=150", "readings.random_turn=new_id", "readings.actuator_noise=per_manoeuvre",
       "readings.message_loss=per_broadcast", "readings.sensor_noise=per_decision", "noise.ir=0.05",
       "readings.spin=arc"},
      {"readings.neighbour_map=persistent", "readings.shared_among=remaining", "readings.beta_count=shared_plus_one",
       "readings.random_turn=reappearing_id", "readings.sensor_noise=false_positive", "noise.ir=0.02",
       "noise.level=0.05"},
  };
  int k = 0;
  for (const auto& sets : readings) {
    SCOPED_TRACE(sets.front());
    std::vector<std::string> common = {"run", "--robots", "10", "--steps", "4000", "--seed", "7", "--set",
                                       "sample_interval=500"};
    for (const auto& kv : sets) common.insert(common.end(), {"--set", kv});
    expect_waking_every_step_changes_nothing(common, "readings-" + std::to_string(k++));
    if (HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace swarm::test
