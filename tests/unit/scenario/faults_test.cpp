// The fault timeline's parser (scenario/faults.hpp): every kind's parameters,
// one-line errors naming file, key and value, the live command form, and the
// scenario's round trip through to_yaml.
#include <gtest/gtest.h>

#include <string>

#include "scenario/faults.hpp"
#include "scenario/scenario.hpp"

namespace swarm::scenario {
namespace {

Scenario with_faults(const std::string& list, int robots = 20) {
  return load_text("robots: " + std::to_string(robots) + "\nfaults: " + list + "\n", "t.yaml");
}

std::string error_of(const std::string& list) {
  try {
    with_faults(list);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FaultParse, LossKindsAndScopes) {
  const auto s = with_faults(
      "[{at: 2000, duration: 1000, kind: loss, p: 1.0},"
      " {at: 10, kind: loss, p: 0.3, senders: [3, 1, 3], receivers: '5-7'},"
      " {at: 10, kind: loss, p: 1, links: [[0, 1]], directed: true, id: oneway},"
      " {at: 0, kind: loss, model: bursty, rate: 0.2, burst: 5}]");
  ASSERT_EQ(s.faults.size(), 4u);
  const Fault& a = s.faults[0];
  EXPECT_EQ(a.kind, FaultKind::kLoss);
  EXPECT_EQ(a.at, 2000);
  ASSERT_TRUE(a.duration);
  EXPECT_EQ(*a.duration, 1000);
  EXPECT_DOUBLE_EQ(a.p, 1.0);
  EXPECT_TRUE(a.senders.all);
  EXPECT_EQ(a.id, "loss-0");
  const Fault& b = s.faults[1];
  EXPECT_EQ(b.senders.ids, (std::vector<int>{1, 3}));
  EXPECT_EQ(b.receivers.ids, (std::vector<int>{5, 6, 7}));
  EXPECT_TRUE(b.receivers.contains(6));
  EXPECT_FALSE(b.receivers.contains(8));
  EXPECT_FALSE(b.duration);
  EXPECT_EQ(s.faults[2].id, "oneway");
  EXPECT_TRUE(s.faults[2].directed);
  ASSERT_EQ(s.faults[2].links.size(), 1u);
  const Fault& g = s.faults[3];
  EXPECT_TRUE(g.bursty);
  // Mean burst 5 messages, stationary bad share 0.2.
  EXPECT_NEAR(g.p_bg, 0.2, 1e-12);
  EXPECT_NEAR(g.p_gb / (g.p_gb + g.p_bg), 0.2, 1e-12);
}

TEST(FaultParse, EveryOtherKind) {
  const auto s = with_faults(
      "[{at: 1, kind: partition, line: {angle: 0}}, {at: 2, kind: partition, region: {x: 1, y: 2, radius: 30}},"
      " {at: 3, kind: partition, sets: [[0, 1], '2-4']}, {at: 4, kind: heal},"
      " {at: 5, kind: range, robots: [0], factor: 0.5}, {at: 6, kind: range, noise: 0.3, lobes: 2, amplitude: 0.4},"
      " {at: 7, kind: delay, steps: 5, jitter: 3, duplicate: 0.1, reorder: true},"
      " {at: 8, kind: kill, robot: 4, duration: 100}, {at: 9, kind: freeze, robots: [1, 2]},"
      " {at: 10, kind: thaw, robots: [1, 2]}, {at: 11, kind: restart, robot: 3},"
      " {at: 12, kind: ir, robot: 5, stuck: off}, {at: 13, kind: light, robots: all},"
      " {at: 14, kind: wheel, robot: 6, side: right, factor: 0.8}, {at: 15, kind: clear, target: loss}]");
  ASSERT_EQ(s.faults.size(), 15u);
  EXPECT_EQ(s.faults[0].split, Fault::Split::kLine);
  EXPECT_FALSE(s.faults[0].point);
  EXPECT_DOUBLE_EQ(s.faults[0].angle_deg, 0.0);
  EXPECT_EQ(s.faults[1].split, Fault::Split::kRegion);
  ASSERT_TRUE(s.faults[1].point);
  EXPECT_DOUBLE_EQ(s.faults[1].radius, 30.0);
  EXPECT_EQ(s.faults[2].sets, (std::vector<std::vector<int>>{{0, 1}, {2, 3, 4}}));
  EXPECT_EQ(s.faults[3].kind, FaultKind::kHeal);
  EXPECT_DOUBLE_EQ(s.faults[4].factor, 0.5);
  EXPECT_EQ(s.faults[5].lobes, 2);
  EXPECT_EQ(s.faults[6].delay, 5);
  EXPECT_TRUE(s.faults[6].reorder);
  EXPECT_EQ(s.faults[7].robots.ids, std::vector<int>{4});
  EXPECT_EQ(s.faults[9].kind, FaultKind::kThaw);
  EXPECT_FALSE(s.faults[11].stuck_on);
  EXPECT_TRUE(s.faults[12].robots.all);
  EXPECT_FALSE(s.faults[13].left_wheel);
  EXPECT_DOUBLE_EQ(s.faults[13].wheel_factor, 0.8);
  EXPECT_EQ(s.faults[14].target, "loss");
}

TEST(FaultParse, BadEntriesGetOneLineNamingKeyAndValue) {
  EXPECT_EQ(error_of("[{at: 5, kind: meteor}]"),
            "t.yaml: key 'faults[0].kind': value 'meteor': unknown fault kind; one of loss, partition, heal, range, "
            "delay, kill, freeze, thaw, restart, ir, light, wheel, clear");
  EXPECT_EQ(error_of("[{at: 5, kind: loss, p: 1.5}]"), "t.yaml: key 'faults[0].p': value '1.5': out of range [0, 1]");
  EXPECT_EQ(error_of("[{kind: loss, p: 0.5}]"),
            "t.yaml: key 'faults[0].at': value '': missing: the step at which the fault starts");
  EXPECT_EQ(error_of("[{at: 5, kind: kill, robot: 20}]"),
            "t.yaml: key 'faults[0].robot': value '20': out of range [0, 19]");
  EXPECT_EQ(error_of("[{at: 5, kind: kill}]"), "t.yaml: key 'faults[0].robots': value '': missing: which robots to kill");
  EXPECT_EQ(error_of("[{at: 5, kind: loss, p: 0.5, colour: red}]"),
            "t.yaml: key 'faults[0].colour': value 'red': unknown key");
  EXPECT_EQ(error_of("[{at: 5, kind: partition, sets: [[0, 1], [1, 2]]}]"),
            "t.yaml: key 'faults[0].sets[1]': value '[1, 2]': robot 1 is in two sets");
  EXPECT_EQ(error_of("[{at: 5, kind: freeze, robots: '9-3'}]"),
            "t.yaml: key 'faults[0].robots': value '9-3': '9-3' is a reversed range");
  EXPECT_EQ(error_of("[{at: 5, kind: restart, robot: 1, duration: 9}]"),
            "t.yaml: key 'faults[0].duration': value '9': a restart has no duration: it acts once");
  EXPECT_EQ(error_of("{at: 5}"),
            "t.yaml: key 'faults': value '{at: 5}': expected a list of entries such as {at: 2000, kind: loss, p: 0.5}");
  EXPECT_EQ(error_of("[{at: 1, kind: heal, id: x}, {at: 2, kind: heal, id: x}]"),
            "t.yaml: key 'faults[1].id': value 'x': two entries have this id");
}

TEST(FaultParse, LiveWordsAndFlowMap) {
  const Fault a = parse_fault_words({"loss", "p=0.25", "duration=500", "senders=[1,2]"}, "swarm fault", 10, 0);
  EXPECT_EQ(a.kind, FaultKind::kLoss);
  EXPECT_EQ(a.at, -1) << "no at: as soon as the world reads it";
  EXPECT_DOUBLE_EQ(a.p, 0.25);
  EXPECT_EQ(a.senders.ids, (std::vector<int>{1, 2}));
  const Fault b = parse_fault_words({"{at: 300, kind: kill, robot: 2}"}, "swarm fault", 10, 1);
  EXPECT_EQ(b.at, 300);
  EXPECT_EQ(b.kind, FaultKind::kKill);
  try {
    parse_fault_words({"loss", "p"}, "swarm fault", 10, 0);
    ADD_FAILURE() << "accepted a word without '='";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "swarm fault: key 'p': value '': expected key=value");
  }
  try {
    parse_fault_words({"kill", "robot=12"}, "swarm fault", 10, 0);
    ADD_FAILURE() << "accepted a robot outside the run";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "swarm fault: key 'fault.robot': value '12': out of range [0, 9]");
  }
}

TEST(FaultParse, RoundTripsThroughTheResolvedScenario) {
  const auto s = with_faults(
      "\n  - at: 100\n    kind: partition\n    line:\n      angle: 45\n"
      "  - {at: 200, duration: 50, kind: loss, model: bursty, p_gb: 0.1, p_bg: 0.5}\n");
  const std::string y = to_yaml(s);
  const auto again = load_text(y, "again.yaml");
  ASSERT_EQ(again.faults.size(), 2u);
  EXPECT_EQ(again.faults[0].yaml, s.faults[0].yaml);
  EXPECT_EQ(again.faults[0].yaml, "{at: 100, kind: partition, line: {angle: 45}}");
  EXPECT_DOUBLE_EQ(again.faults[1].p_gb, 0.1);
  EXPECT_EQ(to_yaml(again), y);
}

TEST(FaultParse, TheShippedFaultScenarioLoads) {
  const auto s = load(std::string(SWARM_SCENARIOS_DIR) + "/faults.yaml", {});
  ASSERT_EQ(s.faults.size(), 6u);
  EXPECT_EQ(s.faults[0].id, "radio");
  EXPECT_TRUE(s.faults[0].bursty);
  EXPECT_EQ(s.faults[2].kind, FaultKind::kKill);
  EXPECT_EQ(*s.faults[2].duration, 10000);
  EXPECT_EQ(s.faults[5].target, "radio");
}

TEST(FaultParse, RobotSetText) {
  EXPECT_EQ(parse_robot_set("0-2,7,5", "x", "ids", 10).ids, (std::vector<int>{0, 1, 2, 5, 7}));
  EXPECT_TRUE(parse_robot_set("all", "x", "ids", 10).all);
  EXPECT_THROW(parse_robot_set("3-x", "x", "ids", 10), ScenarioError);
  EXPECT_THROW(parse_robot_set("", "x", "ids", 10), ScenarioError);
  EXPECT_THROW(parse_robot_set("0-10", "x", "ids", 10), ScenarioError);
}

}  // namespace
}  // namespace swarm::scenario
