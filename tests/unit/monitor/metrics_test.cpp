// The measures of metrics.csv on hand-made configurations: which columns a
// run gets, taxis progress, group distances and mean minimum distances with
// their baselines, insiders and outsiders, and the tracker's state carried
// across a restart.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "monitor/core/metrics.hpp"
#include "monitor/core/run_state.hpp"

namespace swarm::monitor {
namespace {

scenario::Scenario scenario_of(const std::string& yaml) { return scenario::load_text(yaml, "metrics_test"); }

RobotSample robot(int id, double x, double y, int group = 0) {
  RobotSample r;
  r.robot = id;
  r.position = {x, y};
  r.group = group;
  return r;
}

/// The value of column `name` in a row, as a number.
double value(const MetricsRow& r, const MeasureSet& m, const std::string& name) {
  const auto cols = metrics_columns(m);
  const auto nums = metrics_numbers(r, m);
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (cols[i].name == name) return nums[i];
  }
  ADD_FAILURE() << "no column " << name;
  return std::nan("");
}

std::vector<std::string> names(const MeasureSet& m) {
  std::vector<std::string> out;
  for (const auto& c : metrics_columns(m)) out.push_back(c.name);
  return out;
}

TEST(MeasureSet, DecidedByTheScenario) {
  EXPECT_EQ(measures_for(scenario_of("algorithm: beta")), MeasureSet{});
  EXPECT_EQ(measures_for(scenario_of("algorithm: alpha")), MeasureSet{});
  EXPECT_TRUE(measures_for(scenario_of("algorithm: beta\nbeacon: {enabled: true}")).taxis);
  EXPECT_TRUE(measures_for(scenario_of("algorithm: taxis")).taxis);
  EXPECT_TRUE(measures_for(scenario_of("algorithm: axis")).taxis);
  EXPECT_EQ(measures_for(scenario_of("algorithm: concentric")).groups, 3);
  EXPECT_EQ(measures_for(scenario_of("algorithm: concentric\ngroup_betas: [7, 1]")).groups, 3)
      << "labels follow id mod 3 whatever the number of betas";
  EXPECT_EQ(measures_for(scenario_of("algorithm: radial")).groups, 3);
  EXPECT_EQ(measures_for(scenario_of("algorithm: localisation")).groups, 0);
  EXPECT_TRUE(measures_for(scenario_of("algorithm: localisation")).localisation);
  EXPECT_FALSE(measures_for(scenario_of("algorithm: concentric")).localisation);
}

TEST(MetricsColumns, BaseColumnsFirstAndInOrder) {
  const std::vector<std::string> base = {
      "step", "robots", "alive", "components", "largest", "connected", "coherent", "edge_connectivity",
      "vertex_connectivity", "area", "area_per_robot", "area_upper", "area_packed", "centroid_x",
      "centroid_y", "beacon_distance", "axial_ratio", "forward", "turn", "reverse", "stop"};
  auto with_delivered = base;
  with_delivered.insert(with_delivered.end(), {"delivered_components", "delivered_edge_connectivity"});
  EXPECT_EQ(names(MeasureSet{}), with_delivered);
  for (const MeasureSet& m : {MeasureSet{true, 0, false}, MeasureSet{false, 3, false}, MeasureSet{true, 3, true}}) {
    const auto n = names(m);
    ASSERT_GT(n.size(), base.size());
    EXPECT_TRUE(std::equal(base.begin(), base.end(), n.begin()));
  }
  const auto cols = metrics_columns(MeasureSet{});
  for (std::size_t i = 0; i < cols.size(); ++i) EXPECT_EQ(cols[i].integer, i <= 8 || i >= 21) << cols[i].name;
}

TEST(MetricsColumns, OptionalColumnsByMeasure) {
  const auto taxis = names(MeasureSet{true, 0, false});
  EXPECT_EQ(std::vector<std::string>(taxis.begin() + 21, taxis.end()),
            (std::vector<std::string>{"progress", "delivered_components", "delivered_edge_connectivity"}));

  const auto loc = names(MeasureSet{false, 0, true});
  EXPECT_EQ(std::vector<std::string>(loc.begin() + 21, loc.end()),
            (std::vector<std::string>{"swarm_distance", "swarm_distance_sd", "insider_share", "outsider_share",
                                      "insider_distance", "insider_distance_sd", "outsider_distance",
                                      "outsider_distance_sd", "delivered_components", "delivered_edge_connectivity"}));

  const auto groups = names(MeasureSet{false, 3, false});
  // swarm 2 + 3 groups x 2 + 6 ordered pairs x 2.
  EXPECT_EQ(groups.size(), 21u + 2u + 6u + 12u + 2u);
  EXPECT_EQ(groups[21], "swarm_distance");
  EXPECT_EQ(groups[23], "group0_distance");
  EXPECT_EQ(groups[24], "group0_distance_sd");
  EXPECT_EQ(groups[27], "group2_distance");
  EXPECT_EQ(groups[29], "mindist_0_1");
  EXPECT_EQ(groups[30], "mindist_0_1_baseline");
  EXPECT_EQ(groups[31], "mindist_0_2");
  EXPECT_EQ(groups[33], "mindist_1_0");
  EXPECT_EQ(groups[groups.size() - 3], "mindist_2_1_baseline");
  EXPECT_EQ(groups.back(), "delivered_edge_connectivity");
}

TEST(FormatMetric, IntegersRealsAndNoValue) {
  EXPECT_EQ(format_metric(12.0, true), "12");
  EXPECT_EQ(format_metric(-3.0, true), "-3");
  EXPECT_EQ(format_metric(0.123456789, false), "0.123457");
  EXPECT_EQ(format_metric(24512.25, false), "24512.2");
  EXPECT_EQ(format_metric(kNoValue, false), "");
  EXPECT_EQ(format_metric(kNoValue, true), "");
  EXPECT_EQ(format_metric(std::numeric_limits<double>::infinity(), false), "inf");
}

TEST(Taxis, ProgressIsCentroidYSinceTheFirstRow) {
  auto s = scenario_of("algorithm: taxis\nbeacon: {enabled: true, x: 0, y: 1000}");
  MetricsTracker t(s);
  const MeasureSet& m = t.measures();
  std::vector<RobotSample> rs = {robot(0, 0, 10), robot(1, 20, 10), robot(2, 10, 40)};  // centroid (10, 20)
  auto r0 = t.row(0, rs);
  EXPECT_DOUBLE_EQ(r0.centroid_y, 20.0);
  EXPECT_DOUBLE_EQ(value(r0, m, "progress"), 0.0);
  EXPECT_NEAR(r0.beacon_distance, std::hypot(10.0, 980.0), 1e-9);
  for (auto& r : rs) r.position.y() += 15.0;
  auto r1 = t.row(1000, rs);
  EXPECT_DOUBLE_EQ(value(r1, m, "progress"), 15.0);
  EXPECT_NEAR(r1.beacon_distance, std::hypot(10.0, 965.0), 1e-9);
  // A robot lost far behind pulls nothing: only the alive count.
  rs[2].alive = false;
  auto r2 = t.row(2000, rs);
  EXPECT_DOUBLE_EQ(r2.centroid_y, 25.0);
  EXPECT_DOUBLE_EQ(value(r2, m, "progress"), 25.0 - 20.0);
}

TEST(Taxis, NoProgressColumnWithoutABeacon) {
  MetricsTracker t(scenario_of("algorithm: beta"));
  const auto r = t.row(0, {robot(0, 0, 0), robot(1, 5, 0)});
  EXPECT_EQ(metrics_values(r, t.measures()).size(), 23u);
}

/// A robot that heard `senders` in the last round.
RobotSample hearing(int id, double x, std::vector<int> senders, bool alive = true) {
  RobotSample r = robot(id, x, 0);
  r.heard = std::move(senders);
  r.alive = alive;
  return r;
}

TEST(DeliveredGraph, EdgesWhereTheRadioCarriedAMessageEitherWay) {
  // Five robots in a row, all within range of their neighbours (the range graph is a path or more).
  // The radio carried 0-1 (both ways), 1-2 (only 2 heard 1), 3-4; nothing between 2 and 3.
  std::vector<RobotSample> rs = {hearing(0, 0, {1}), hearing(1, 10, {0}), hearing(2, 20, {1}), hearing(3, 30, {4}),
                                 hearing(4, 40, {})};
  const CommGraph g = delivered_graph(rs);
  EXPECT_EQ(g.size(), 5);
  EXPECT_EQ(g.edge_count(), 3);
  EXPECT_TRUE(g.adjacent(1, 2)) << "one way is enough";
  EXPECT_FALSE(g.adjacent(2, 3));
  EXPECT_EQ(delivered_components(rs), (std::vector<int>{0, 0, 0, 1, 1}));
  MetricsTracker t(scenario_of("algorithm: beta"));
  auto r = t.row(100, rs);
  EXPECT_EQ(r.components, 1) << "the range graph is whole";
  EXPECT_EQ(r.delivered_components, 2);
  EXPECT_EQ(r.delivered_edge_connectivity, 0);
  EXPECT_DOUBLE_EQ(value(r, t.measures(), "delivered_components"), 2.0);
  // 2 hears 3 again: one component, a path (edge connectivity 1).
  rs[2].heard = {1, 3};
  r = t.row(200, rs);
  EXPECT_EQ(r.delivered_components, 1);
  EXPECT_EQ(r.delivered_edge_connectivity, 1);
  // A dead robot is no vertex, and what it heard or said counts for nothing.
  rs[2].alive = false;
  EXPECT_EQ(delivered_components(rs), (std::vector<int>{0, 0, -1, 1, 1}));
  EXPECT_EQ(delivered_graph(rs).size(), 4);
  // Senders that are no robot of the snapshot are ignored.
  rs[4].heard = {17, -1};
  EXPECT_EQ(delivered_graph(rs).edge_count(), 2);
}

TEST(Groups, MeanDistanceOfEachGroupToTheSwarmCentroid) {
  MetricsTracker t(scenario_of("algorithm: concentric\ncomm_range: 100"));
  const MeasureSet& m = t.measures();
  // Three rings around the origin: group 0 at 10, group 1 at 30, group 2 at 50.
  std::vector<RobotSample> rs;
  int id = 0;
  for (int g = 0; g < 3; ++g) {
    const double radius = 10.0 + 20.0 * g;
    for (int k = 0; k < 4; ++k) {
      const double a = k * std::numbers::pi / 2.0;
      rs.push_back(robot(id++, radius * std::cos(a), radius * std::sin(a), g));
    }
  }
  const auto r = t.row(0, rs);
  EXPECT_NEAR(r.centroid_x, 0.0, 1e-12);
  EXPECT_NEAR(value(r, m, "group0_distance"), 10.0, 1e-12);
  EXPECT_NEAR(value(r, m, "group1_distance"), 30.0, 1e-12);
  EXPECT_NEAR(value(r, m, "group2_distance"), 50.0, 1e-12);
  EXPECT_NEAR(value(r, m, "group1_distance_sd"), 0.0, 1e-12);
  EXPECT_NEAR(value(r, m, "swarm_distance"), 30.0, 1e-12);
  EXPECT_NEAR(value(r, m, "swarm_distance_sd"), std::sqrt(800.0 / 3.0), 1e-12);
}

TEST(Groups, SpreadWithinAGroup) {
  MetricsTracker t(scenario_of("algorithm: radial\ncomm_range: 100"));
  const MeasureSet& m = t.measures();
  // Centroid at the origin; group 0 at distances 10 and 30 (mean 20, sd 10).
  const std::vector<RobotSample> rs = {robot(0, 10, 0, 0), robot(1, -30, 0, 0), robot(2, 0, 20, 1),
                                       robot(3, 0, -20, 1), robot(4, 20, 0, 2)};
  const auto r = t.row(0, rs);
  ASSERT_NEAR(r.centroid_x, 0.0, 1e-12);
  EXPECT_NEAR(value(r, m, "group0_distance"), 20.0, 1e-12);
  EXPECT_NEAR(value(r, m, "group0_distance_sd"), 10.0, 1e-12);
  EXPECT_NEAR(value(r, m, "group2_distance_sd"), 0.0, 1e-12);
}

TEST(Groups, MeanMinimumDistanceIsPerOrderedPair) {
  MetricsTracker t(scenario_of("algorithm: radial\ncomm_range: 200"));
  const MeasureSet& m = t.measures();
  // Group 0: (0,0), (10,0); group 1: (0,5), (100,0); group 2: (50, 0).
  std::vector<RobotSample> rs = {robot(0, 0, 0, 0), robot(1, 10, 0, 0), robot(2, 0, 5, 1), robot(3, 100, 0, 1),
                                 robot(4, 50, 0, 2)};
  const auto r = t.row(0, rs);
  const double d01 = (5.0 + std::hypot(10.0, 5.0)) / 2.0;  // each of group 0 to its nearest in group 1
  const double d10 = (5.0 + 90.0) / 2.0;                   // each of group 1 to its nearest in group 0
  EXPECT_NEAR(value(r, m, "mindist_0_1"), d01, 1e-12);
  EXPECT_NEAR(value(r, m, "mindist_1_0"), d10, 1e-12);
  EXPECT_NEAR(value(r, m, "mindist_2_0"), 40.0, 1e-12);
  EXPECT_NEAR(value(r, m, "mindist_0_2"), (50.0 + 40.0) / 2.0, 1e-12);
  EXPECT_NEAR(value(r, m, "mindist_1_2"), (std::hypot(50.0, 5.0) + 50.0) / 2.0, 1e-12);
  EXPECT_NEAR(value(r, m, "mindist_2_1"), 50.0, 1e-12);
  // The first row is its own baseline.
  EXPECT_NEAR(value(r, m, "mindist_0_1_baseline"), d01, 1e-12);
  EXPECT_NEAR(value(r, m, "mindist_1_0_baseline"), d10, 1e-12);

  // The groups separate; the baseline stays where they started.
  for (auto& x : rs) {
    if (x.group == 1) x.position.x() += 300.0;
  }
  const auto later = t.row(1000, rs);
  EXPECT_NEAR(value(later, m, "mindist_0_1"), (std::hypot(300.0, 5.0) + std::hypot(290.0, 5.0)) / 2.0, 1e-9);
  EXPECT_NEAR(value(later, m, "mindist_0_1_baseline"), d01, 1e-12);
  EXPECT_NEAR(value(later, m, "mindist_1_0_baseline"), d10, 1e-12);
}

TEST(Groups, EmptyGroupGivesEmptyColumnsAndDeadRobotsDoNotCount) {
  MetricsTracker t(scenario_of("algorithm: concentric\ngroup_betas: [7, 1]"));
  const MeasureSet& m = t.measures();
  // Nobody carries group 2; robot 2 of group 1 is dead.
  std::vector<RobotSample> rs = {robot(0, 0, 0, 0), robot(1, 10, 0, 1), robot(2, 1000, 0, 1)};
  rs[2].alive = false;
  const auto r = t.row(0, rs);
  EXPECT_NEAR(value(r, m, "group1_distance"), 5.0, 1e-12);
  EXPECT_NEAR(value(r, m, "mindist_0_1"), 10.0, 1e-12);
  EXPECT_TRUE(std::isnan(value(r, m, "group2_distance")));
  EXPECT_TRUE(std::isnan(value(r, m, "mindist_0_2")));
  EXPECT_TRUE(std::isnan(value(r, m, "mindist_2_1_baseline")));
  const auto text = metrics_values(r, m);
  const auto cols = metrics_columns(m);
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (cols[i].name == "group2_distance") {
      EXPECT_EQ(text[i], "");
    }
    if (cols[i].name == "group1_distance") {
      EXPECT_EQ(text[i], "5");
    }
  }
  // A baseline waits for the first row where the pair exists.
  rs.push_back(robot(3, 0, 20, 2));
  const auto r1 = t.row(1000, rs);
  EXPECT_NEAR(value(r1, m, "mindist_0_2_baseline"), 20.0, 1e-12);
}

TEST(Localisation, SharesAndDistancesBesideTheSwarms) {
  MetricsTracker t(scenario_of("algorithm: localisation\ncomm_range: 100"));
  const MeasureSet& m = t.measures();
  // Centroid at the origin: one insider in the middle, two outsiders at 40.
  std::vector<RobotSample> rs = {robot(0, 0, 0), robot(1, 40, 0), robot(2, -40, 0), robot(3, 0, 10), robot(4, 0, -10)};
  rs[0].insider = true;
  rs[1].outsider = true;
  rs[2].outsider = true;
  const auto r = t.row(0, rs);
  EXPECT_DOUBLE_EQ(value(r, m, "insider_share"), 0.2);
  EXPECT_DOUBLE_EQ(value(r, m, "outsider_share"), 0.4);
  EXPECT_NEAR(value(r, m, "insider_distance"), 0.0, 1e-12);
  EXPECT_NEAR(value(r, m, "insider_distance_sd"), 0.0, 1e-12);
  EXPECT_NEAR(value(r, m, "outsider_distance"), 40.0, 1e-12);
  EXPECT_NEAR(value(r, m, "swarm_distance"), 20.0, 1e-12);
  EXPECT_LT(value(r, m, "insider_distance"), value(r, m, "swarm_distance"));
  EXPECT_GT(value(r, m, "outsider_distance"), value(r, m, "swarm_distance"));
  // No insider at all: share 0, no distance.
  rs[0].insider = false;
  const auto r1 = t.row(1000, rs);
  EXPECT_DOUBLE_EQ(value(r1, m, "insider_share"), 0.0);
  EXPECT_TRUE(std::isnan(value(r1, m, "insider_distance")));
}

TEST(RunMeans, OptionalColumnsAveragedOverTheRowsWithAValue) {
  const MeasureSet m{false, 0, true};
  RunMeans means;
  MetricsRow a, b;
  a.insider_distance = 10.0;
  a.insider_share = 0.1;
  b.insider_distance = kNoValue;
  b.insider_share = 0.3;
  means.add(a, false, m);
  means.add(b, true, m);
  means.finish();
  ASSERT_EQ(means.rows, 2);
  auto mean_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < means.extra_names.size(); ++i) {
      if (means.extra_names[i] == name) return means.extra_sum[i];
    }
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(mean_of("insider_distance"), 10.0);
  EXPECT_DOUBLE_EQ(mean_of("insider_share"), 0.2);
  EXPECT_TRUE(std::isnan(mean_of("outsider_distance")));
}

/// A little run: two robots drift apart (the swarm splits), odometry grows.
std::vector<std::vector<RobotSample>> drifting_run(int snapshots) {
  std::vector<std::vector<RobotSample>> out;
  for (int k = 0; k < snapshots; ++k) {
    std::vector<RobotSample> rs = {robot(0, 0, 0.5 * k, 0), robot(1, 2.0 * k, 0, 1), robot(2, 5, 5, 2)};
    for (auto& r : rs) {
      r.steps[0] = static_cast<std::uint64_t>(70 * k);
      r.steps[1] = static_cast<std::uint64_t>(30 * k + r.robot);
    }
    out.push_back(rs);
  }
  return out;
}

TEST(TrackerState, ARestoredTrackerCarriesOnExactly) {
  const auto s = scenario_of(
      "algorithm: radial\nbeacon: {enabled: true}\ncomm_range: 40\ncadence: 10\ncoherence_cadences: 5\n"
      "check_interval: 10\nsample_interval: 50\nclock: {max_steps: 2}");
  const auto snaps = drifting_run(60);  // disconnected from about k = 20, declared 50 steps later
  auto record = [&](MetricsTracker& t, int k, std::vector<std::string>& rows) {
    const std::int64_t step = 10 * k;
    t.check(step, snaps[static_cast<std::size_t>(k)]);
    if (step % 50 == 0) {
      const auto r = t.row(step, snaps[static_cast<std::size_t>(k)]);
      std::string line;
      for (const auto& v : metrics_values(r, t.measures())) line += v + ",";
      rows.push_back(line);
    }
  };
  std::vector<std::string> whole, split;
  MetricsTracker a(s);
  for (int k = 0; k < 60; ++k) record(a, k, whole);
  ASSERT_FALSE(a.coherent()) << "the run exercises the coherence tracking";

  for (int cut : {1, 22, 25, 37}) {
    split.clear();
    MetricsTracker b(s);
    for (int k = 0; k < cut; ++k) record(b, k, split);
    // Through the state file's text, as a restarted monitor reads it.
    MonitorState st;
    st.tracker = b.state();
    const auto restored = state_from_json(state_to_json(st));
    EXPECT_EQ(restored.tracker, b.state());
    MetricsTracker c(s, restored.tracker);
    for (int k = cut; k < 60; ++k) record(c, k, split);
    EXPECT_EQ(split, whole) << "cut at snapshot " << cut;
    EXPECT_EQ(c.declared_at(), a.declared_at());
  }
}

TEST(MonitorStateJson, RoundTripsEveryField) {
  MonitorState s;
  s.run_id = "/tmp/run";
  s.columns = "step,robots";
  s.snapshot_step = 1200;
  s.last_row_step = 1000;
  s.samples = 2;
  s.final_seen = true;
  s.resumes = 3;
  s.tracker.declared = true;
  s.tracker.declared_at = 900;
  s.tracker.disconnected_since = 100;
  s.tracker.last_steps = {1, 2, 3, 18446744073709551615ull};
  s.tracker.last_row_has_odometry = true;
  s.tracker.start_centroid_y = -3.25;
  s.tracker.mindist_baseline = {kNoValue, 0.1, 1.0 / 3.0};
  s.means.rows = 2;
  s.means.value["area"] = 12345.678901234567;
  s.means.extra_names = {"progress"};
  s.means.extra_sum = {0.1 + 0.2};
  s.means.extra_count = {2};
  s.marks = {10, 20, 30, 4};
  s.startup_s = 0.5;
  s.wall_s = 12.25;
  s.dropped_messages = 7;
  s.wakes = 99;
  const auto t = state_from_json(state_to_json(s));
  EXPECT_EQ(t.run_id, s.run_id);
  EXPECT_EQ(t.columns, s.columns);
  EXPECT_EQ(t.snapshot_step, 1200);
  EXPECT_EQ(t.last_row_step, 1000);
  EXPECT_EQ(t.samples, 2);
  EXPECT_TRUE(t.final_seen);
  EXPECT_EQ(t.resumes, 3);
  EXPECT_EQ(t.tracker, s.tracker);
  EXPECT_EQ(t.means.value, s.means.value) << "doubles come back bit for bit";
  EXPECT_EQ(t.means.extra_sum, s.means.extra_sum);
  EXPECT_EQ(t.means.extra_names, s.means.extra_names);
  EXPECT_EQ(t.marks, s.marks);
  EXPECT_EQ(t.wakes, 99u);
  EXPECT_THROW(state_from_json("{\"version\": 1}"), std::runtime_error);
  EXPECT_THROW(state_from_json("not json"), std::runtime_error);
}

}  // namespace
}  // namespace swarm::monitor

namespace swarm::monitor {
namespace {

TEST(MeasureTable, EveryColumnHasItsMeasureAndTheMeansKeepTheirNames) {
  // Every column of the fullest run belongs to one row of the table, by name.
  for (const auto& c : metrics_columns(MeasureSet{true, kGroupCount, true})) {
    ASSERT_NE(c.measure, nullptr) << c.name;
    EXPECT_EQ(measure_of(c.name), c.measure) << c.name;
    EXPECT_EQ(c.integer, c.measure->integer) << c.name;
  }
  EXPECT_EQ(measure_of("no_such_measure"), nullptr);
  // summary.json's and monitor.state's 14 means by name (the run folder's contract).
  std::vector<std::string> names;
  for (const auto& [name, sum] : RunMeans{}.value) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"area", "area_packed", "area_per_robot", "area_upper", "axial_ratio",
                                             "beacon_distance", "components", "edge_connectivity", "forward",
                                             "largest", "reverse", "stop", "turn", "vertex_connectivity"}));
  const std::string json = measures_json();
  EXPECT_NE(json.find("\"name\": \"mindist_{g}_{h}_baseline\""), std::string::npos);
  EXPECT_NE(json.find("\"pattern\": \"^group[0-9]_distance$\""), std::string::npos);
}

}  // namespace
}  // namespace swarm::monitor
