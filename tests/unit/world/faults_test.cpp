// Unit tests of the world's fault engine (world_server/core/faults.hpp) through
// World: each fault kind changes what it should and nothing else. Fault values
// are built directly (no YAML parser), so these tests stand on their own.
#include "world_server/core/faults.hpp"
#include "world_server/core/world.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace swarm::world {
namespace {

using scenario::Fault;
using scenario::FaultKind;
using scenario::RobotSet;
using scenario::Scenario;
using test::drive;
using Action = ProcessOrder::Action;

// ---------------------------------------------------------------- helpers

/// Hand-placed robots, no noise, standing still.
Scenario still(const std::vector<std::array<double, 3>>& poses) {
  Scenario s = test::placed(poses);
  s.speed = 0.0;
  return s;
}

/// side x side robots on a square grid of `spacing` (all within comm range 40 when small).
Scenario dense(int side, double spacing = 5.0) {
  std::vector<std::array<double, 3>> poses;
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) poses.push_back({x * spacing, y * spacing, 0.0});
  }
  return still(poses);
}

/// Robots on the x axis at the given abscissae, heading +x.
Scenario on_line(const std::vector<double>& xs) {
  std::vector<std::array<double, 3>> poses;
  for (double x : xs) poses.push_back({x, 0.0, 0.0});
  return still(poses);
}

RobotSet ids(std::vector<int> v) {
  RobotSet s;
  s.all = false;
  std::sort(v.begin(), v.end());
  s.ids = std::move(v);
  return s;
}

Fault fault(FaultKind k, std::int64_t at, const std::string& id = "") {
  Fault f;
  f.kind = k;
  f.at = at;
  f.id = id.empty() ? std::string(fault_kind_name(k)) + "-x" : id;
  f.yaml = std::string("{kind: ") + fault_kind_name(k) + "}";
  return f;
}

Command stop(int robot, std::int64_t step, std::int64_t hold_until = 1000000) {
  return drive(robot, step, 0.0, 0.0, hold_until, Motion::kStop);
}

/// Robot `sender` broadcasts at the current step; returns the robots reached.
std::vector<int> say(World& w, int sender, int round = 0) {
  Command c = stop(sender, w.step());
  Payload p;
  p.sender = sender;
  p.round = round;
  c.broadcast = p;
  EXPECT_EQ(w.validate(c), "");
  return w.apply(c);
}

/// Starts the step's faults, takes and answers every due robot's frame (stop,
/// long hold), then advances. Returns the orders of the step.
std::vector<ProcessOrder> idle_step(World& w) {
  auto orders = w.begin_step();
  for (int i : w.due()) {
    w.take_frame(i);
    w.apply(stop(i, w.step()));
  }
  w.advance();
  return orders;
}

bool has(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

/// Every sender's broadcast at the current step; set of (sender, receiver).
std::set<std::pair<int, int>> links_now(World& w) {
  std::set<std::pair<int, int>> out;
  for (int s = 0; s < w.size(); ++s) {
    if (!w.alive(s)) continue;
    for (int r : say(w, s)) out.insert({s, r});
  }
  return out;
}

std::vector<Event> events_of(World& w, const std::string& kind) {
  std::vector<Event> out;
  for (auto& e : w.drain_events()) {
    if (e.kind == kind) out.push_back(e);
  }
  return out;
}

// ---------------------------------------------------------------- loss

TEST(FaultLoss, GlobalIidShareIsOneMinusP) {
  World w(dense(5));
  Fault f = fault(FaultKind::kLoss, 0);
  f.p = 0.3;
  w.schedule(f);
  w.begin_step();
  long delivered = 0;
  long attempted = 0;
  for (int round = 0; round < 100; ++round) {
    for (int s = 0; s < w.size(); ++s) {
      delivered += static_cast<long>(say(w, s).size());
      attempted += w.size() - 1;
    }
    w.advance();
    for (int i = 0; i < w.size(); ++i) w.take_frame(i);
  }
  const double share = static_cast<double>(delivered) / static_cast<double>(attempted);
  const double sigma = std::sqrt(0.7 * 0.3 / static_cast<double>(attempted));
  EXPECT_NEAR(share, 0.7, 3.0 * sigma);
}

TEST(FaultLoss, PerSenderLosesOnlyThatSendersMessages) {
  World w(dense(4));
  Fault f = fault(FaultKind::kLoss, 0);
  f.p = 0.5;
  f.senders = ids({3});
  w.schedule(f);
  w.begin_step();
  long from3 = 0;
  for (int round = 0; round < 200; ++round) {
    for (int s = 0; s < w.size(); ++s) {
      const auto reached = say(w, s);
      if (s == 3) {
        from3 += static_cast<long>(reached.size());
      } else {
        EXPECT_EQ(reached.size(), static_cast<std::size_t>(w.size() - 1)) << "sender " << s;
      }
    }
  }
  const double share = static_cast<double>(from3) / (200.0 * 15.0);
  EXPECT_NEAR(share, 0.5, 3.0 * std::sqrt(0.25 / 3000.0));
}

TEST(FaultLoss, PerReceiverLosesOnlyMessagesToIt) {
  World w(dense(3));
  Fault f = fault(FaultKind::kLoss, 0);
  f.p = 1.0;
  f.receivers = ids({4});
  w.schedule(f);
  w.begin_step();
  for (int s = 0; s < w.size(); ++s) {
    const auto reached = say(w, s);
    EXPECT_FALSE(has(reached, 4));
    EXPECT_EQ(reached.size(), static_cast<std::size_t>(s == 4 ? 8 : 7));
  }
}

TEST(FaultLoss, DirectedLinkIsAsymmetric) {
  World w(on_line({0, 10, 20}));
  Fault f = fault(FaultKind::kLoss, 0);
  f.p = 1.0;
  f.links = {{0, 1}};
  f.directed = true;
  w.schedule(f);
  w.begin_step();
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(say(w, 0), (std::vector<int>{2}));     // 0 -> 1 lost
    EXPECT_EQ(say(w, 1), (std::vector<int>{0, 2}));  // 1 -> 0 intact
    EXPECT_EQ(say(w, 2), (std::vector<int>{0, 1}));
  }
}

TEST(FaultLoss, UndirectedLinkLosesBothWays) {
  World w(on_line({0, 10, 20}));
  Fault f = fault(FaultKind::kLoss, 0);
  f.p = 1.0;
  f.links = {{0, 1}};
  w.schedule(f);
  w.begin_step();
  EXPECT_EQ(say(w, 0), (std::vector<int>{2}));
  EXPECT_EQ(say(w, 1), (std::vector<int>{2}));
  EXPECT_EQ(say(w, 2), (std::vector<int>{0, 1}));
}

/// Loss on link 0 -> 1 over `n` messages of world `w` (robots 0 and 1 in
/// range, faults started): mean loss and mean run length of losses.
std::pair<double, double> loss_runs(World& w, int n) {
  int lost = 0;
  int runs = 0;
  bool prev = false;
  for (int k = 0; k < n; ++k) {
    const bool l = say(w, 0).empty();
    lost += l ? 1 : 0;
    if (l && !prev) ++runs;
    prev = l;
  }
  return {static_cast<double>(lost) / n, runs > 0 ? static_cast<double>(lost) / runs : 0.0};
}

/// The same with fault `f` alone on two robots 10 units apart.
std::pair<double, double> loss_runs(const Fault& f, int n) {
  World w(on_line({0, 10}));
  w.schedule(f);
  w.begin_step();
  return loss_runs(w, n);
}

TEST(FaultLoss, BurstyLossHasTheMeanRateAndLongRuns) {
  // Rate 0.2 in bursts of mean length 5: p_bg = 1/5, p_gb / (p_gb + p_bg) = 0.2.
  Fault f = fault(FaultKind::kLoss, 0);
  f.bursty = true;
  f.p_bg = 0.2;
  f.p_gb = 0.05;
  f.loss_good = 0.0;
  f.loss_bad = 1.0;
  const auto [rate, run] = loss_runs(f, 40000);
  EXPECT_NEAR(rate, 0.2, 0.03);
  EXPECT_GT(run, 2.5);
  EXPECT_NEAR(run, 5.0, 0.6);
  Fault iid = fault(FaultKind::kLoss, 0);
  iid.p = 0.2;
  const auto [irate, irun] = loss_runs(iid, 40000);
  EXPECT_NEAR(irate, 0.2, 0.015);
  EXPECT_LT(irun, 1.5);  // 1 / (1 - 0.2) = 1.25
}

TEST(FaultLoss, SeveralEntriesCombine) {
  World w(on_line({0, 10}));
  Fault a = fault(FaultKind::kLoss, 0, "a");
  a.p = 0.5;
  Fault b = fault(FaultKind::kLoss, 0, "b");
  b.p = 0.5;
  w.schedule(a);
  w.schedule(b);
  w.begin_step();
  const int n = 20000;
  const double delivered = 1.0 - loss_runs(w, n).first;
  EXPECT_NEAR(delivered, 0.25, 3.0 * std::sqrt(0.25 * 0.75 / n));
}

TEST(FaultLoss, BaseMessageLossStillApplies) {
  Scenario s = on_line({0, 10});
  s.noise.message_loss = 0.5;
  World w(s);
  Fault f = fault(FaultKind::kLoss, 0);
  f.p = 0.5;
  w.schedule(f);
  w.begin_step();
  const int n = 20000;
  const double delivered = 1.0 - loss_runs(w, n).first;
  EXPECT_NEAR(delivered, 0.25, 3.0 * std::sqrt(0.25 * 0.75 / n));
}

// ---------------------------------------------------------------- partition

TEST(FaultPartition, SetsCutAcrossKeepWithinAndHealRestores) {
  World w(dense(3));  // 9 robots, all in range
  const auto before = links_now(w);
  ASSERT_EQ(before.size(), 72u);
  Fault f = fault(FaultKind::kPartition, 1, "p");
  f.split = Fault::Split::kSets;
  f.sets = {{0, 1, 2}, {3, 4}};
  w.schedule(f);
  Fault h = fault(FaultKind::kHeal, 3);
  h.target = "p";
  w.schedule(h);
  idle_step(w);
  w.begin_step();
  auto side = [](int i) { return i <= 2 ? 0 : i <= 4 ? 1 : 2; };
  const auto during = links_now(w);
  for (int s = 0; s < 9; ++s) {
    for (int r = 0; r < 9; ++r) {
      if (s == r) continue;
      EXPECT_EQ(during.count({s, r}) == 1, side(s) == side(r)) << s << " -> " << r;
    }
  }
  w.advance();
  w.begin_step();
  EXPECT_EQ(links_now(w), during);  // memberships fixed
  w.advance();
  w.begin_step();  // step 3: healed
  EXPECT_EQ(links_now(w), before);
  EXPECT_TRUE(w.faults().active().empty());
}

TEST(FaultPartition, LineThroughTheCentroidSplitsLeftFromRight) {
  World w(on_line({-20, -5, 6, 19}));  // centroid x = 0
  Fault f = fault(FaultKind::kPartition, 0);
  f.split = Fault::Split::kLine;
  f.angle_deg = 90.0;
  w.schedule(f);
  w.begin_step();
  EXPECT_EQ(say(w, 0), (std::vector<int>{1}));
  EXPECT_EQ(say(w, 1), (std::vector<int>{0}));
  EXPECT_EQ(say(w, 2), (std::vector<int>{3}));
  EXPECT_EQ(say(w, 3), (std::vector<int>{2}));
  Fault h = fault(FaultKind::kHeal, -1);  // no target: every partition
  w.schedule(h);
  w.begin_step();
  EXPECT_EQ(say(w, 1), (std::vector<int>{0, 2, 3}));
}

TEST(FaultPartition, LineThroughAPointAtAnAngle) {
  // A horizontal line (angle 0) through (0, 5): robots below and above.
  World w(still({{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {10, 10, 0}}));
  Fault f = fault(FaultKind::kPartition, 0);
  f.split = Fault::Split::kLine;
  f.angle_deg = 0.0;
  f.point = Eigen::Vector2d(0.0, 5.0);
  w.schedule(f);
  w.begin_step();
  EXPECT_EQ(say(w, 0), (std::vector<int>{1}));
  EXPECT_EQ(say(w, 2), (std::vector<int>{3}));
}

TEST(FaultPartition, RegionInsideVersusOutside) {
  World w(on_line({0, 5, 20, 25}));
  Fault f = fault(FaultKind::kPartition, 0);
  f.split = Fault::Split::kRegion;
  f.point = Eigen::Vector2d(0.0, 0.0);
  f.radius = 10.0;
  w.schedule(f);
  w.begin_step();
  EXPECT_EQ(say(w, 0), (std::vector<int>{1}));
  EXPECT_EQ(say(w, 1), (std::vector<int>{0}));
  EXPECT_EQ(say(w, 2), (std::vector<int>{3}));
  EXPECT_EQ(say(w, 3), (std::vector<int>{2}));
}

// ---------------------------------------------------------------- range

TEST(FaultRange, FactorShortensOnlyThatRobotsTransmitRange) {
  World w(on_line({0, 19, 21, 35}));
  Fault f = fault(FaultKind::kRange, 0);
  f.factor = 0.5;
  f.robots = ids({0});
  w.schedule(f);
  w.begin_step();
  EXPECT_EQ(say(w, 0), (std::vector<int>{1}));      // heard only within 20
  EXPECT_TRUE(has(say(w, 3), 0));                   // still hears others at 35
  EXPECT_TRUE(has(say(w, 2), 0));
  EXPECT_EQ(say(w, 1), (std::vector<int>{0, 2, 3}));  // others keep comm_range
}

TEST(FaultRange, AbsoluteRangeBeyondTheGridCell) {
  World w(on_line({0, 39, 90, 120}));
  Fault f = fault(FaultKind::kRange, 0);
  f.range = 100.0;
  f.robots = ids({0});
  w.schedule(f);
  w.begin_step();
  EXPECT_EQ(say(w, 0), (std::vector<int>{1, 2}));
  EXPECT_EQ(say(w, 2), (std::vector<int>{3}));
}

TEST(FaultRange, LobesMakeTheRangeDependOnBearing) {
  // Robot 0 heading +x; range 40 (1 + 0.5 cos b): 60 ahead, 20 behind, 40 sideways.
  World w(still({{0, 0, 0}, {50, 0, 0}, {-30, 0, 0}, {0, 35, 0}, {0, -45, 0}}));
  Fault f = fault(FaultKind::kRange, 0);
  f.lobes = 1;
  f.amplitude = 0.5;
  f.robots = ids({0});
  w.schedule(f);
  w.begin_step();
  EXPECT_EQ(say(w, 0), (std::vector<int>{1, 3}));
  EXPECT_TRUE(has(say(w, 2), 0));  // the receiving side is unchanged
}

TEST(FaultRange, NoiseGivesFixedDifferentRangesPerRobot) {
  Scenario s = dense(4);
  s.seed = 7;
  World w(s);
  Fault f = fault(FaultKind::kRange, 0);
  f.range_noise = 0.5;
  w.schedule(f);
  w.begin_step();
  std::set<double> ranges;
  std::vector<double> first;
  for (int i = 0; i < w.size(); ++i) {
    const double r = w.faults().reach(i);
    EXPECT_GE(r, 20.0);
    EXPECT_LE(r, 60.0);
    ranges.insert(r);
    first.push_back(r);
  }
  EXPECT_EQ(ranges.size(), static_cast<std::size_t>(w.size()));
  for (int k = 0; k < 10; ++k) idle_step(w);
  for (int i = 0; i < w.size(); ++i) EXPECT_EQ(w.faults().reach(i), first[static_cast<std::size_t>(i)]);
  // The same seed draws the same ranges.
  World w2(s);
  w2.schedule(f);
  w2.begin_step();
  for (int i = 0; i < w.size(); ++i) EXPECT_EQ(w2.faults().reach(i), first[static_cast<std::size_t>(i)]);
}

// ---------------------------------------------------------------- delay

/// Steps (after the broadcast step) at which robot 1's frames contained robot 0's messages.
std::vector<std::int64_t> arrivals(World& w, std::int64_t sent, int steps) {
  std::vector<std::int64_t> out;
  for (int k = 0; k < steps; ++k) {
    w.advance();
    const Frame f = w.take_frame(1);
    for (const auto& d : f.deliveries) {
      if (d.step == sent) out.push_back(f.step - sent);
    }
  }
  return out;
}

TEST(FaultDelay, ReleasedExactlyDelayStepsLater) {
  World w(on_line({0, 10, 20}));
  Fault f = fault(FaultKind::kDelay, 0);
  f.delay = 5;
  f.robots = ids({1});
  w.schedule(f);
  w.begin_step();
  EXPECT_EQ(say(w, 0), (std::vector<int>{1, 2}));
  EXPECT_FALSE(w.has_pending(1));
  EXPECT_TRUE(w.has_pending(2));  // not delayed: readable at the next step
  // Without the fault it would be read at step 1: now 5 steps later.
  EXPECT_EQ(arrivals(w, 0, 10), (std::vector<std::int64_t>{6}));
}

TEST(FaultDelay, JitterStaysWithinBounds) {
  World w(on_line({0, 10}));
  Fault f = fault(FaultKind::kDelay, 0);
  f.delay = 2;
  f.jitter = 3;
  w.schedule(f);
  w.begin_step();
  std::map<std::int64_t, int> lateness;
  for (int k = 0; k < 400; ++k) {
    say(w, 0, k);
    w.advance();
    for (const auto& d : w.take_frame(1).deliveries) ++lateness[w.step() - d.step];
  }
  // Read 1 + delay + uniform{0..jitter} steps after sending.
  ASSERT_FALSE(lateness.empty());
  EXPECT_EQ(lateness.begin()->first, 3);
  EXPECT_EQ(lateness.rbegin()->first, 6);
  EXPECT_EQ(lateness.size(), 4u);
}

TEST(FaultDelay, DuplicateRate) {
  World w(on_line({0, 10}));
  Fault f = fault(FaultKind::kDelay, 0);
  f.delay = 1;
  f.jitter = 2;
  f.duplicate = 0.3;
  w.schedule(f);
  w.begin_step();
  const int n = 5000;
  long copies = 0;
  for (int k = 0; k < n; ++k) {
    say(w, 0, k);
    w.advance();
    copies += static_cast<long>(w.take_frame(1).deliveries.size());
  }
  for (int k = 0; k < 5; ++k) {
    w.advance();
    copies += static_cast<long>(w.take_frame(1).deliveries.size());
  }
  EXPECT_NEAR(static_cast<double>(copies - n) / n, 0.3, 3.0 * std::sqrt(0.21 / n));
}

/// Fraction of frames of robot 0 (several senders each step) not in sender order.
double out_of_order(bool reorder) {
  World w(dense(3));
  Fault f = fault(FaultKind::kDelay, 0);
  f.robots = ids({0});
  f.reorder = reorder;
  w.schedule(f);
  w.begin_step();
  int shuffled = 0;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    for (int s = 1; s < w.size(); ++s) say(w, s, k);
    w.advance();
    const Frame fr = w.take_frame(0);
    EXPECT_EQ(fr.deliveries.size(), 8u);
    std::vector<int> senders;
    for (const auto& d : fr.deliveries) senders.push_back(d.payload.sender);
    if (!std::is_sorted(senders.begin(), senders.end())) ++shuffled;
  }
  return static_cast<double>(shuffled) / n;
}

TEST(FaultDelay, ReorderShufflesFramesWithoutItOrderIsKept) {
  EXPECT_GT(out_of_order(true), 0.5);
  EXPECT_EQ(out_of_order(false), 0.0);
}

// ---------------------------------------------------------------- process faults

TEST(FaultProcess, KillWithDurationKillsThenAsksForARestart) {
  World w(on_line({0, 10, 20}));
  Fault f = fault(FaultKind::kKill, 2, "k");
  f.robots = ids({1});
  f.duration = 3;
  w.schedule(f);
  EXPECT_TRUE(idle_step(w).empty());  // step 0
  EXPECT_TRUE(idle_step(w).empty());  // step 1
  w.drain_events();
  EXPECT_EQ(w.begin_step(), (std::vector<ProcessOrder>{{1, Action::kKill}}));  // step 2
  EXPECT_FALSE(w.alive(1));
  EXPECT_FALSE(has(w.due(), 1));
  EXPECT_FALSE(w.awaiting_restart(1));
  const auto ev = w.drain_events();
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].kind, "fault_started");
  EXPECT_EQ(ev[0].robot, 1);
  EXPECT_EQ(ev[0].detail, "id=k {kind: kill}");
  EXPECT_EQ(ev[1].kind, "robot_lost");
  EXPECT_EQ(say(w, 0), (std::vector<int>{2}));
  w.advance();
  EXPECT_TRUE(idle_step(w).empty());  // step 3
  EXPECT_TRUE(idle_step(w).empty());  // step 4
  EXPECT_EQ(w.begin_step(), (std::vector<ProcessOrder>{{1, Action::kRestart}}));  // step 5
  EXPECT_TRUE(w.awaiting_restart(1));
  EXPECT_EQ(w.awaiting_restart(), (std::vector<int>{1}));
  EXPECT_FALSE(w.alive(1));
  EXPECT_EQ(events_of(w, "restart_requested").size(), 1u);
  w.revive(1, "respawned");
  EXPECT_FALSE(w.awaiting_restart(1));
  EXPECT_TRUE(w.alive(1));
  EXPECT_TRUE(has(w.due(), 1));
}

TEST(FaultProcess, KillWithoutDurationIsPermanent) {
  World w(on_line({0, 10}));
  Fault f = fault(FaultKind::kKill, 0);
  w.schedule(f);
  EXPECT_EQ(w.begin_step(), (std::vector<ProcessOrder>{{0, Action::kKill}, {1, Action::kKill}}));
  EXPECT_EQ(w.alive_count(), 0);
  for (int k = 0; k < 20; ++k) EXPECT_TRUE(idle_step(w).empty());
  EXPECT_TRUE(w.awaiting_restart().empty());
}

TEST(FaultProcess, RestartKillsAndReturnsOnlyARestartOrder) {
  World w(on_line({0, 10, 20}));
  Fault f = fault(FaultKind::kRestart, 1);
  f.robots = ids({2});
  w.schedule(f);
  idle_step(w);
  EXPECT_EQ(w.begin_step(), (std::vector<ProcessOrder>{{2, Action::kRestart}}));
  EXPECT_FALSE(w.alive(2));
  EXPECT_TRUE(w.awaiting_restart(2));
  EXPECT_FALSE(has(w.due(), 2));
  w.advance();
  EXPECT_TRUE(w.awaiting_restart(2));
  w.revive(2, "respawned");
  EXPECT_FALSE(w.awaiting_restart(2));
  EXPECT_TRUE(has(w.due(), 2));
}

TEST(FaultProcess, FrozenRobotKeepsMovingHearsNothingAndIsDueAtOnceAfterThaw) {
  World w(on_line({0, 10, 20}));
  Fault f = fault(FaultKind::kFreeze, 1, "fz");
  f.robots = ids({0});
  w.schedule(f);
  Fault t = fault(FaultKind::kThaw, 10);
  t.robots = ids({0});
  w.schedule(t);
  // Step 0: robot 0 drives forward, holding until 1000.
  w.begin_step();
  for (int i : w.due()) {
    w.take_frame(i);
    w.apply(i == 0 ? drive(0, 0, 0.1, 0.1, 1000) : stop(i, 0));
  }
  w.advance();
  w.drain_events();
  EXPECT_EQ(w.begin_step(), (std::vector<ProcessOrder>{{0, Action::kStop}}));  // step 1
  EXPECT_TRUE(w.frozen(0));
  EXPECT_TRUE(w.alive(0));
  EXPECT_EQ(events_of(w, "robot_frozen").size(), 1u);
  const double x1 = w.truth()[0].pose.position.x();
  for (int k = 1; k < 10; ++k) {
    EXPECT_FALSE(has(w.due(), 0));
    EXPECT_FALSE(w.needs_frame(0, 1));
    EXPECT_EQ(say(w, 1), (std::vector<int>{2}));  // deliveries to it dropped
    w.advance();
    if (k < 9) {
      EXPECT_TRUE(w.begin_step().empty());
    }
  }
  EXPECT_NEAR(w.truth()[0].pose.position.x() - x1, 0.9, 1e-4);  // motors still run
  EXPECT_EQ(w.begin_step(), (std::vector<ProcessOrder>{{0, Action::kCont}}));  // step 10
  EXPECT_FALSE(w.frozen(0));
  EXPECT_TRUE(has(w.due(), 0));  // at once, although its hold runs to 1000
  EXPECT_FALSE(w.has_pending(0));
  const auto ev = w.drain_events();
  std::vector<std::string> kinds;
  for (const auto& e : ev) kinds.push_back(e.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{"fault_started", "robot_thawed", "fault_ended"}));
  EXPECT_TRUE(w.faults().active().empty());
  EXPECT_EQ(say(w, 1), (std::vector<int>{0, 2}));
}

TEST(FaultProcess, FreezeDurationThawsAtItsEnd) {
  World w(on_line({0, 10}));
  Fault f = fault(FaultKind::kFreeze, 0);
  f.duration = 4;
  w.schedule(f);
  EXPECT_EQ(idle_step(w), (std::vector<ProcessOrder>{{0, Action::kStop}, {1, Action::kStop}}));
  for (int k = 1; k < 4; ++k) {
    EXPECT_TRUE(w.due().empty());
    EXPECT_TRUE(idle_step(w).empty());
  }
  EXPECT_EQ(w.begin_step(), (std::vector<ProcessOrder>{{0, Action::kCont}, {1, Action::kCont}}));
  EXPECT_EQ(w.due(), (std::vector<int>{0, 1}));
}

// ---------------------------------------------------------------- sensors, wheels

TEST(FaultSensor, IrStuckOnAndStuckOff) {
  // 1 sees 0 behind it (back) and 2 ahead (front left/right boundary): distances 6.
  World w(on_line({0, 6, 12, 100}));
  const Frame before = w.take_frame(1);
  EXPECT_TRUE(before.ir.back);
  Fault on = fault(FaultKind::kIr, 0, "on");
  on.robots = ids({3});
  on.stuck_on = true;
  Fault off = fault(FaultKind::kIr, 0, "off");
  off.robots = ids({1});
  off.stuck_on = false;
  w.schedule(on);
  w.schedule(off);
  w.begin_step();  // forces this step's readings too
  EXPECT_EQ(w.take_frame(3).ir, (IrReading{true, true, true}));
  EXPECT_EQ(w.take_frame(1).ir, (IrReading{false, false, false}));
  const IrReading other = w.take_frame(2).ir;
  w.advance();
  EXPECT_EQ(w.take_frame(3).ir, (IrReading{true, true, true}));
  EXPECT_EQ(w.take_frame(1).ir, (IrReading{false, false, false}));
  EXPECT_EQ(w.take_frame(2).ir, other);
  Fault c = fault(FaultKind::kClear, -1);
  c.target = "ir";
  w.schedule(c);
  w.begin_step();
  EXPECT_EQ(w.take_frame(1).ir, before.ir);
  EXPECT_EQ(w.take_frame(3).ir, (IrReading{}));
}

TEST(FaultSensor, LightBlindReadsDark) {
  Scenario s = on_line({0, 20});
  s.beacon.enabled = true;
  World w(s);
  ASSERT_TRUE(w.take_frame(0).lit);
  Fault f = fault(FaultKind::kLight, 0);
  f.robots = ids({0});
  w.schedule(f);
  w.begin_step();
  EXPECT_FALSE(w.take_frame(0).lit);
  EXPECT_TRUE(w.take_frame(1).lit);
  w.advance();
  EXPECT_FALSE(w.take_frame(0).lit);
  EXPECT_TRUE(w.take_frame(1).lit);
}

TEST(FaultWheel, FactorHalvesThatWheelsOdometry) {
  World w(on_line({0, 50}));
  Fault f = fault(FaultKind::kWheel, 0);
  f.robots = ids({0});
  f.left_wheel = true;
  f.wheel_factor = 0.5;
  w.schedule(f);
  w.begin_step();
  w.apply(drive(0, 0, 0.1, 0.1, 1000));
  w.apply(drive(1, 0, 0.1, 0.1, 1000));
  for (int k = 0; k < 100; ++k) w.advance();
  const Frame a = w.take_frame(0);
  const Frame b = w.take_frame(1);
  EXPECT_NEAR(a.odometry_left, 5.0, 1e-9);
  EXPECT_NEAR(a.odometry_right, 10.0, 1e-9);
  EXPECT_NEAR(b.odometry_left, 10.0, 1e-9);
  EXPECT_NEAR(b.odometry_right, 10.0, 1e-9);
  // The body follows the actual wheels: robot 0 turned left, robot 1 went straight.
  const auto t = w.truth();
  EXPECT_GT(t[0].pose.theta, 0.1);
  EXPECT_NEAR(t[1].pose.theta, 0.0, 1e-9);
}

// ---------------------------------------------------------------- timeline

TEST(FaultTimeline, ClearById) {
  World w(on_line({0, 10}));
  Fault a = fault(FaultKind::kLoss, 0, "a");
  a.p = 1.0;
  a.links = {{0, 1}};
  a.directed = true;
  Fault b = fault(FaultKind::kLoss, 0, "b");
  b.p = 1.0;
  b.links = {{1, 0}};
  b.directed = true;
  w.schedule(a);
  w.schedule(b);
  Fault c = fault(FaultKind::kClear, 2);
  c.target = "a";
  w.schedule(c);
  idle_step(w);
  w.begin_step();
  EXPECT_TRUE(say(w, 0).empty());
  EXPECT_TRUE(say(w, 1).empty());
  w.advance();
  w.drain_events();
  w.begin_step();
  EXPECT_EQ(say(w, 0), (std::vector<int>{1}));
  EXPECT_TRUE(say(w, 1).empty());
  const auto ended = events_of(w, "fault_ended");
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].detail.rfind("id=a ", 0), 0u);
}

TEST(FaultTimeline, ClearByKind) {
  World w(on_line({0, 10}));
  Fault a = fault(FaultKind::kLoss, 0, "a");
  a.p = 1.0;
  Fault b = fault(FaultKind::kPartition, 0, "b");
  b.split = Fault::Split::kSets;
  b.sets = {{0}};
  w.schedule(a);
  w.schedule(b);
  Fault c = fault(FaultKind::kClear, 1);
  c.target = "loss";
  w.schedule(c);
  idle_step(w);
  w.begin_step();
  ASSERT_EQ(w.faults().active().size(), 1u);
  EXPECT_EQ(w.faults().active()[0].f.id, "b");
  EXPECT_TRUE(say(w, 0).empty());  // the partition still holds
}

TEST(FaultTimeline, DurationEndsTheEntry) {
  World w(on_line({0, 10}));
  Fault a = fault(FaultKind::kLoss, 3);
  a.p = 1.0;
  a.duration = 4;
  w.schedule(a);
  for (int k = 0; k < 10; ++k) {
    w.begin_step();
    const bool lost = say(w, 0).empty();
    EXPECT_EQ(lost, k >= 3 && k < 7) << "step " << k;
    w.advance();
  }
}

TEST(FaultTimeline, AFutureEntryDoesNothingBeforeItsStep) {
  World w(dense(3));
  Fault f = fault(FaultKind::kKill, 50);
  w.schedule(f);
  for (int k = 0; k < 50; ++k) {
    EXPECT_TRUE(idle_step(w).empty());
    EXPECT_EQ(w.alive_count(), 9);
  }
  EXPECT_EQ(w.begin_step().size(), 9u);
  EXPECT_EQ(w.alive_count(), 0);
}

TEST(FaultTimeline, LiveEntryStartsAtTheCurrentStep) {
  World w(on_line({0, 10}));
  idle_step(w);
  w.begin_step();
  Fault f = fault(FaultKind::kFreeze, -1);
  f.robots = ids({1});
  w.schedule(f);
  EXPECT_EQ(w.begin_step(), (std::vector<ProcessOrder>{{1, Action::kStop}}));  // a second call starts it
  EXPECT_EQ(w.faults().active()[0].start, 1);
  EXPECT_TRUE(w.begin_step().empty());
}

TEST(FaultTimeline, ScenarioFaultsAreScheduledByTheConstructor) {
  Scenario s = on_line({0, 10});
  Fault f = fault(FaultKind::kLoss, 0);
  f.p = 1.0;
  s.faults.push_back(f);
  World w(s);
  w.begin_step();
  EXPECT_TRUE(say(w, 0).empty());
}

// ---------------------------------------------------------------- determinism

struct Trace {
  std::vector<RobotTruth> truth;
  std::vector<std::string> frames;  // every frame, serialised
};

std::string serialise(const Frame& f) {
  std::string out = std::to_string(f.robot) + "@" + std::to_string(f.step) + " ir" +
                    std::to_string(f.ir.front_left) + std::to_string(f.ir.front_right) +
                    std::to_string(f.ir.back) + " lit" + std::to_string(f.lit);
  char buf[64];
  std::snprintf(buf, sizeof buf, " %a %a", f.odometry_left, f.odometry_right);
  out += buf;
  for (const auto& d : f.deliveries) {
    out += " d" + std::to_string(d.step) + ":" + std::to_string(d.payload.sender) + "/" +
           std::to_string(d.payload.round);
  }
  return out;
}

Trace run(const Scenario& s, int steps, const std::vector<Fault>& faults) {
  World w(s);
  for (const auto& f : faults) w.schedule(f);
  Trace t;
  const double turn = s.turn_rate_rad() * s.body_radius;
  for (int k = 0; k < steps; ++k) {
    w.begin_step();
    for (int i : w.due()) {
      const Frame f = w.take_frame(i);
      t.frames.push_back(serialise(f));
      const bool obstacle = f.ir.front_left || f.ir.front_right;
      Command c = obstacle ? drive(i, f.step, turn, -turn, f.step + 3, Motion::kTurn)
                           : drive(i, f.step, 0.05, 0.05, f.step + 1 + (i * 7 + f.step) % 40);
      if ((f.step + i) % 25 == 0 || !f.deliveries.empty()) {
        Payload p;
        p.sender = i;
        p.round = static_cast<int>(f.step);
        c.broadcast = p;
      }
      w.apply(c);
    }
    w.advance();
  }
  t.truth = w.truth();
  return t;
}

void expect_same(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) ASSERT_EQ(a.frames[k], b.frames[k]) << "frame " << k;
  ASSERT_EQ(a.truth.size(), b.truth.size());
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    EXPECT_EQ(a.truth[i].pose.position.x(), b.truth[i].pose.position.x());
    EXPECT_EQ(a.truth[i].pose.position.y(), b.truth[i].pose.position.y());
    EXPECT_EQ(a.truth[i].pose.theta, b.truth[i].pose.theta);
    EXPECT_EQ(a.truth[i].alive, b.truth[i].alive);
    for (int m = 0; m < 4; ++m) EXPECT_EQ(a.truth[i].steps[m], b.truth[i].steps[m]);
  }
}

Scenario noisy() {
  Scenario s;  // random start, default noise (actuator, light and message loss 2 %)
  s.robots = 20;
  s.seed = 42;
  s.noise.ir = 0.05;
  s.beacon.enabled = true;
  return s;
}

TEST(FaultDeterminism, NoFaultActiveIsByteIdenticalToNoFaultAtAll) {
  const Scenario s = noisy();
  Fault later = fault(FaultKind::kLoss, 1000000);
  later.p = 0.5;
  Fault ended = fault(FaultKind::kIr, 5, "short");
  ended.robots = ids({3});
  ended.duration = 0;  // starts and ends at once
  const Trace a = run(s, 2000, {});
  const Trace b = run(s, 2000, {later, ended});
  expect_same(a, b);
}

std::vector<Fault> busy_timeline() {
  Fault bursty = fault(FaultKind::kLoss, 100, "bursty");
  bursty.bursty = true;
  bursty.p_gb = 0.05;
  bursty.p_bg = 0.2;
  Fault range = fault(FaultKind::kRange, 200);
  range.range_noise = 0.3;
  range.lobes = 2;
  range.amplitude = 0.2;
  Fault delay = fault(FaultKind::kDelay, 300);
  delay.delay = 2;
  delay.jitter = 4;
  delay.duplicate = 0.2;
  delay.reorder = true;
  Fault part = fault(FaultKind::kPartition, 400);
  part.duration = 300;
  Fault freeze = fault(FaultKind::kFreeze, 500);
  freeze.robots = ids({1, 2});
  freeze.duration = 200;
  Fault wheel = fault(FaultKind::kWheel, 600);
  wheel.robots = ids({4});
  return {bursty, range, delay, part, freeze, wheel};
}

TEST(FaultDeterminism, RunsWithFaultsRepeatForTheSameSeed) {
  const Scenario s = noisy();
  const Trace a = run(s, 1500, busy_timeline());
  const Trace b = run(s, 1500, busy_timeline());
  expect_same(a, b);
  // And the faults did change the run.
  const Trace c = run(s, 1500, {});
  EXPECT_NE(a.frames, c.frames);
}

}  // namespace
}  // namespace swarm::world
