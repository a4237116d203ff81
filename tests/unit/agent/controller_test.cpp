// Unit tests of the robot's pure controller (robot_agent/core/controller.hpp):
// the algorithms' rule (react), the cadence round, the two control layers and
// the time contract (waking at every step == waking only at announced events).
#include "robot_agent/core/controller.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include "common/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <vector>

namespace swarm::agent {
namespace {

using scenario::Algorithm;
using test::nlist;
using test::params;
using test::steady;

// ---------------------------------------------------------------- helpers

Message msg(int sender, std::vector<int> neighbours = {}, int round = 0) {
  Message m;
  m.sender = sender;
  m.round = round;
  m.neighbours = std::move(neighbours);
  return m;
}

struct Ir {
  bool left = false;
  bool right = false;
  bool back = false;
  bool operator==(const Ir&) const = default;
};

/// Calls a controller at every step, from `start`, keeping the last decision.
class Driver {
 public:
  explicit Driver(ControllerParams p, int id = 0, std::uint64_t seed = 1, std::int64_t start = 0)
      : p_(p), c_(id, p, seed), now_(start) {}

  const Decision& tick(Ir ir = {}, std::vector<Message> heard = {}) {
    Observation o;
    o.step = now_;
    o.ir_left = ir.left;
    o.ir_right = ir.right;
    o.ir_back = ir.back;
    o.heard = std::move(heard);
    last_ = c_.step(o);
    EXPECT_GT(last_.hold_until, now_) << "hold_until must lie after the step, at step " << now_;
    last_step_ = now_;
    ++now_;
    return last_;
  }

  /// Ticks (messages delivered at the first tick) until a broadcast; returns its step.
  std::int64_t run_round(const std::vector<Message>& at_start = {}, int limit = 100000) {
    for (int i = 0; i < limit; ++i) {
      tick({}, i == 0 ? at_start : std::vector<Message>{});
      if (last_.broadcast) return last_step_;
    }
    ADD_FAILURE() << "no broadcast within " << limit << " steps";
    return -1;
  }

  const Decision& last() const { return last_; }
  std::int64_t last_step() const { return last_step_; }
  std::int64_t now() const { return now_; }
  Controller& controller() { return c_; }
  const ControllerParams& params() const { return p_; }

  /// Wheel speed of an on-the-spot turn at the turn rate.
  double turn_wheel() const { return p_.turn_rate_rad * p_.wheelbase / 2.0; }

 private:
  ControllerParams p_;
  Controller c_;
  std::int64_t now_;
  Decision last_;
  std::int64_t last_step_ = 0;
};

/// A turn on the spot; dir +1 counter-clockwise (right wheel forward), -1 clockwise.
void expect_turn(const Driver& d, int dir) {
  const Wheels& w = d.last().wheels;
  EXPECT_EQ(w.kind, MotionKind::kTurn) << "step " << d.last_step();
  EXPECT_NEAR(w.left, -dir * d.turn_wheel(), 1e-12) << "step " << d.last_step();
  EXPECT_NEAR(w.right, dir * d.turn_wheel(), 1e-12) << "step " << d.last_step();
  // The turn rate the wheels give: (right - left) / wheelbase = turn_rate.
  EXPECT_NEAR(std::abs(w.right - w.left) / d.params().wheelbase, d.params().turn_rate_rad, 1e-12);
}

void expect_forward(const Driver& d) {
  const Wheels& w = d.last().wheels;
  EXPECT_EQ(w.kind, MotionKind::kForward) << "step " << d.last_step();
  EXPECT_DOUBLE_EQ(w.left, d.params().speed) << "step " << d.last_step();
  EXPECT_DOUBLE_EQ(w.right, d.params().speed) << "step " << d.last_step();
}

int turn_dir(const Wheels& w) { return w.right > w.left ? 1 : -1; }

// ---------------------------------------------------------------- parameters

TEST(ControllerParamsFrom, TakesTheScenarioValues) {
  scenario::Scenario s;
  const auto d = ControllerParams::from(s);
  EXPECT_EQ(d.algorithm, Algorithm::kBeta);
  EXPECT_EQ(d.alpha, 6);
  EXPECT_EQ(d.beta, 2);
  EXPECT_EQ(d.cadence, 100);
  EXPECT_DOUBLE_EQ(d.speed, 0.01);
  EXPECT_NEAR(d.turn_rate_rad, kPi / 180.0, 1e-15);
  EXPECT_EQ(d.reverse_steps, 50);
  EXPECT_DOUBLE_EQ(d.wheelbase, 4.0);
  s.algorithm = Algorithm::kAlpha;
  s.alpha = 9;
  s.beta = 4;
  s.cadence = 150;
  s.speed = 0.02;
  s.turn_rate_deg = 2.0;
  s.reverse_steps = 20;
  s.body_radius = 1.5;
  s.clock.probability = 0.5;
  s.clock.max_steps = 3;
  const auto p = ControllerParams::from(s);
  EXPECT_EQ(p.algorithm, Algorithm::kAlpha);
  EXPECT_EQ(p.alpha, 9);
  EXPECT_EQ(p.beta, 4);
  EXPECT_EQ(p.cadence, 150);
  EXPECT_DOUBLE_EQ(p.speed, 0.02);
  EXPECT_NEAR(p.turn_rate_rad, 2.0 * kPi / 180.0, 1e-15);
  EXPECT_EQ(p.reverse_steps, 20);
  EXPECT_DOUBLE_EQ(p.wheelbase, 3.0);
  EXPECT_DOUBLE_EQ(p.clock.probability, 0.5);
  EXPECT_EQ(p.clock.max_steps, 3);
}

// ---------------------------------------------------------------- react(): alpha

TEST(ReactAlpha, BackWhenDegreeFallsBelowAlpha) {
  auto p = params(Algorithm::kAlpha);
  p.alpha = 6;
  // k = 2 < lastK = 3 and 2 < 6.
  EXPECT_EQ(react(p, nlist({msg(1), msg(2)}), {1, 2, 3}, 3), Reaction::kBack);
  // k = 0 < lastK = 1.
  EXPECT_EQ(react(p, {}, {1}, 1), Reaction::kBack);
  // k = 5 < lastK = 6, 5 < 6.
  EXPECT_EQ(react(p, nlist({msg(1), msg(2), msg(3), msg(4), msg(5)}), {1, 2, 3, 4, 5, 6}, 6), Reaction::kBack);
}

TEST(ReactAlpha, NoBackWhenDegreeFallsButStaysAtOrAboveAlpha) {
  auto p = params(Algorithm::kAlpha);
  p.alpha = 3;
  // k = 3 < lastK = 4 but k >= alpha: no reaction.
  EXPECT_EQ(react(p, nlist({msg(1), msg(2), msg(3)}), {1, 2, 3, 4}, 4), Reaction::kNone);
  // k = 4 < lastK = 6, k > alpha.
  EXPECT_EQ(react(p, nlist({msg(1), msg(2), msg(3), msg(4)}), {1, 2, 3, 4, 5, 6}, 6), Reaction::kNone);
  // The same fall below alpha does react.
  p.alpha = 4;
  EXPECT_EQ(react(p, nlist({msg(1), msg(2), msg(3)}), {1, 2, 3, 4}, 4), Reaction::kBack);
}

TEST(ReactAlpha, RandomWhenDegreeRises) {
  auto p = params(Algorithm::kAlpha);
  p.alpha = 6;
  EXPECT_EQ(react(p, nlist({msg(1)}), {}, 0), Reaction::kRandom);
  EXPECT_EQ(react(p, nlist({msg(1), msg(2), msg(3)}), {1, 2}, 2), Reaction::kRandom);
  // Far above alpha too.
  EXPECT_EQ(react(p, nlist({msg(1), msg(2), msg(3), msg(4), msg(5), msg(6), msg(7), msg(8)}),
                  {1, 2, 3, 4, 5, 6, 7}, 7),
            Reaction::kRandom);
}

TEST(ReactAlpha, NoneWhenDegreeUnchanged) {
  auto p = params(Algorithm::kAlpha);
  p.alpha = 6;
  EXPECT_EQ(react(p, {}, {}, 0), Reaction::kNone);
  // Same degree even though the members changed: alpha only counts.
  EXPECT_EQ(react(p, nlist({msg(1), msg(5)}), {1, 2}, 2), Reaction::kNone);
}

// ---------------------------------------------------------------- react(): beta

TEST(ReactBeta, LostRobotSharedByAtMostBetaNeighboursGivesBack) {
  auto p = params(Algorithm::kBeta);
  p.beta = 2;
  // Lost 9; current neighbours 1, 2, 3; two of them (1, 2) still hear 9: 2 <= beta.
  const auto cur = nlist({msg(1, {9, 2}), msg(2, {9, 1}), msg(3, {1, 2})});
  EXPECT_EQ(react(p, cur, {1, 2, 3, 9}, 4), Reaction::kBack);
  // Nobody shares it at all.
  EXPECT_EQ(react(p, nlist({msg(1, {2}), msg(2, {1})}), {1, 2, 9}, 3), Reaction::kBack);
  // Everyone lost.
  EXPECT_EQ(react(p, {}, {4}, 1), Reaction::kBack);
}

TEST(ReactBeta, LostRobotSharedByMoreThanBetaNeighboursGivesNoBack) {
  auto p = params(Algorithm::kBeta);
  p.beta = 2;
  // Lost 9, shared by 1, 2, 3: 3 > beta. Degree fell (4 -> 3): no reaction.
  const auto cur = nlist({msg(1, {9}), msg(2, {9, 1}), msg(3, {9, 2})});
  EXPECT_EQ(react(p, cur, {1, 2, 3, 9}, 4), Reaction::kNone);
  // Same lost robot, but the degree rose (new neighbours 4, 5): RANDOM.
  const auto cur2 = nlist({msg(1, {9}), msg(2, {9}), msg(3, {9}), msg(4), msg(5)});
  EXPECT_EQ(react(p, cur2, {1, 2, 3, 9}, 4), Reaction::kRandom);
  // Raising beta to 3 makes the same situation a BACK.
  p.beta = 3;
  EXPECT_EQ(react(p, cur, {1, 2, 3, 9}, 4), Reaction::kBack);
}

TEST(ReactBeta, OneUnderSharedLostRobotAmongSeveralGivesBack) {
  auto p = params(Algorithm::kBeta);
  p.beta = 1;
  // Lost 7, 8, 9: 7 and 9 shared by 1, 2, 3 (3 > 1); 8 shared by 2 only (1 <= 1).
  const auto cur = nlist({msg(1, {7, 9}), msg(2, {7, 8, 9}), msg(3, {7, 9})});
  EXPECT_EQ(react(p, cur, {1, 2, 3, 7, 8, 9}, 6), Reaction::kBack);
  // The under-shared one listed last, or first, in the old list: same answer.
  const auto cur2 = nlist({msg(1, {7, 8}), msg(2, {7, 8, 9}), msg(3, {7, 8})});
  EXPECT_EQ(react(p, cur2, {1, 2, 3, 7, 8, 9}, 6), Reaction::kBack);
  // Give 8 a second sharer: no lost robot is under-shared any more.
  const auto cur3 = nlist({msg(1, {7, 8, 9}), msg(2, {7, 8, 9}), msg(3, {7, 9})});
  EXPECT_EQ(react(p, cur3, {1, 2, 3, 7, 8, 9}, 6), Reaction::kNone);
}

TEST(ReactBeta, NothingLostAndDegreeRisesGivesRandom) {
  auto p = params(Algorithm::kBeta);
  p.beta = 2;
  EXPECT_EQ(react(p, nlist({msg(1), msg(2), msg(3)}), {1, 2}, 2), Reaction::kRandom);
  EXPECT_EQ(react(p, nlist({msg(1)}), {}, 0), Reaction::kRandom);
  // Nothing lost, degree unchanged: nothing.
  EXPECT_EQ(react(p, nlist({msg(1), msg(2)}), {1, 2}, 2), Reaction::kNone);
  EXPECT_EQ(react(p, {}, {}, 0), Reaction::kNone);
}

// ---------------------------------------------------------------- react(): basic

TEST(ReactBasic, AnyLostGivesBackNewGivesRandom) {
  auto p = params(Algorithm::kBasic);
  // One lost among many, even though all others share it.
  const auto cur = nlist({msg(1, {9}), msg(2, {9}), msg(3, {9}), msg(4, {9})});
  EXPECT_EQ(react(p, cur, {1, 2, 3, 4, 9}, 5), Reaction::kBack);
  // Lost and new at once: BACK wins.
  EXPECT_EQ(react(p, nlist({msg(1), msg(5)}), {1, 2}, 2), Reaction::kBack);
  // A new neighbour, none lost.
  EXPECT_EQ(react(p, nlist({msg(1), msg(2)}), {1}, 1), Reaction::kRandom);
  // Nothing changed.
  EXPECT_EQ(react(p, nlist({msg(1), msg(2)}), {1, 2}, 2), Reaction::kNone);
  EXPECT_EQ(react(p, {}, {}, 0), Reaction::kNone);
}

// ---------------------------------------------------------------- the cadence round

TEST(ControllerRound, FirstRoundEndsWithinCadenceAndBroadcastsHeardIds) {
  std::set<std::int64_t> phases;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const std::int64_t start = 1000 + static_cast<std::int64_t>(seed);
    Driver d(params(Algorithm::kBeta), 4, seed, start);
    // Heard at the first step: duplicates and unsorted arrival.
    d.tick({}, {msg(7, {1}), msg(3), msg(7, {2, 3}), msg(12)});
    ASSERT_FALSE(d.last().broadcast) << "a round cannot end at the first step";
    const std::int64_t end = d.run_round();
    const std::int64_t after = end - start;
    EXPECT_GE(after, 1) << "seed " << seed;
    EXPECT_LE(after, d.params().cadence) << "seed " << seed;
    phases.insert(after);
    ASSERT_TRUE(d.last().broadcast);
    const Message& b = *d.last().broadcast;
    EXPECT_EQ(b.sender, 4);
    EXPECT_EQ(b.round, 0);
    const std::vector<int> expected{3, 7, 12};
    EXPECT_EQ(b.neighbours, expected) << "seed " << seed;
    EXPECT_EQ(d.controller().status().degree, static_cast<int>(expected.size()));
  }
  // The phase is random: 40 seeds do not all start their rounds together.
  EXPECT_GE(phases.size(), 10u);
}

TEST(ControllerRound, OneBroadcastPerRoundWithConsecutiveRoundNumbers) {
  // Without clock perturbation: exactly every cadence steps.
  {
    Driver d(steady(), 2, 5);
    std::vector<std::int64_t> at;
    std::vector<int> rounds;
    for (int i = 0; i < 2000; ++i) {
      d.tick();
      if (d.last().broadcast) {
        at.push_back(d.last_step());
        rounds.push_back(d.last().broadcast->round);
        EXPECT_EQ(d.last().broadcast->sender, 2);
      }
    }
    ASSERT_GE(at.size(), 19u);
    ASSERT_LE(at.size(), 20u);
    for (std::size_t i = 0; i < at.size(); ++i) {
      EXPECT_EQ(rounds[i], static_cast<int>(i));
      if (i > 0) {
        EXPECT_EQ(at[i] - at[i - 1], 100);
      }
    }
  }
  // With the default clock perturbation: rounds last cadence +- max_steps, some not cadence.
  {
    Driver d(params(Algorithm::kBeta), 2, 6);
    std::vector<std::int64_t> at;
    for (int i = 0; i < 50000; ++i) {
      d.tick();
      if (d.last().broadcast) {
        EXPECT_EQ(d.last().broadcast->round, static_cast<int>(at.size()));
        at.push_back(d.last_step());
      }
    }
    int perturbed = 0;
    for (std::size_t i = 1; i < at.size(); ++i) {
      const auto gap = at[i] - at[i - 1];
      EXPECT_GE(gap, 90);
      EXPECT_LE(gap, 110);
      if (gap != 100) ++perturbed;
    }
    EXPECT_GT(perturbed, 5);
    EXPECT_GT(at.size(), 450u);
    EXPECT_LT(at.size(), 550u);
  }
}

TEST(ControllerRound, DegreeIsDistinctSendersOfLastCompletedRound) {
  Driver d(steady(), 0, 3);
  std::int64_t end = d.run_round();
  const std::vector<std::vector<int>> rounds = {{5, 2, 5, 9}, {}, {1}, {4, 4, 4, 3, 8, 1, 2}, {6, 6}};
  for (const auto& senders : rounds) {
    ASSERT_TRUE(d.last().broadcast);
    EXPECT_EQ(d.controller().status().degree, static_cast<int>(d.last().broadcast->neighbours.size()));
    // Deliver the senders spread over the round (never on its last step).
    std::set<int> distinct;
    for (int t = 1; t <= 100; ++t) {
      std::vector<Message> heard;
      if (!senders.empty() && t < 100 && t % 10 == 1) {
        const std::size_t idx = static_cast<std::size_t>(t / 10);
        if (idx < senders.size()) {
          heard.push_back(msg(senders[idx]));
          distinct.insert(senders[idx]);
        }
      }
      const int degree_before = d.controller().status().degree;
      d.tick({}, heard);
      if (t < 100) {
        EXPECT_FALSE(d.last().broadcast) << "t=" << t;
        // Mid-round the degree is still the last completed round's.
        EXPECT_EQ(d.controller().status().degree, degree_before);
      }
    }
    ASSERT_TRUE(d.last().broadcast);
    EXPECT_EQ(d.last_step(), end + 100);
    end = d.last_step();
    const std::vector<int> expected(distinct.begin(), distinct.end());
    EXPECT_EQ(d.last().broadcast->neighbours, expected);
    EXPECT_EQ(d.controller().status().degree, static_cast<int>(distinct.size()));
  }
}

// ---------------------------------------------------------------- communication manoeuvres

/// Brings a controller (steady params, cadence 100) to a BACK decided at a
/// round end; returns that step. Round 1 hears robot 5 (RANDOM), rounds 2, 3
/// hear it again (the RANDOM turn ends), round 4 does not: 5 is lost, shared
/// by nobody -> BACK.
std::int64_t reach_back(Driver& d) {
  const std::int64_t e0 = d.run_round();
  const std::int64_t e1 = d.run_round({msg(5)});
  EXPECT_EQ(e1, e0 + 100);
  d.run_round({msg(5)});
  d.run_round({msg(5)});
  EXPECT_EQ(d.controller().status().state, State::kForward) << "the RANDOM turn should be over";
  const std::int64_t e4 = d.run_round();
  EXPECT_EQ(e4, e0 + 400);
  EXPECT_EQ(d.controller().status().state, State::kBack);
  return e4;
}

TEST(ControllerManoeuvre, BackTurnLasts180StepsAndIgnoresTheNextRound) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Driver d(steady(Algorithm::kBeta), 0, seed);
    const std::int64_t e4 = reach_back(d);
    const int dir = turn_dir(d.last().wheels);
    expect_turn(d, dir);
    // The next round hears two new robots: k rises (RANDOM), but the U-turn is
    // still going (180 > cadence): refractory, the decision is ignored.
    for (std::int64_t t = e4 + 1; t < e4 + 180; ++t) {
      d.tick({}, t == e4 + 1 ? std::vector<Message>{msg(6), msg(7)} : std::vector<Message>{});
      expect_turn(d, dir);
      EXPECT_EQ(d.controller().status().state, State::kBack) << "step " << t;
      EXPECT_EQ(d.last().broadcast.has_value(), t == e4 + 100) << "step " << t;
      if (t == e4 + 100) {
        EXPECT_EQ(d.controller().status().degree, 2);
      }
    }
    // 180 steps of turning at 1 degree per step: 180 degrees.
    for (std::int64_t t = e4 + 180; t < e4 + 200; ++t) {
      d.tick();
      expect_forward(d);
      EXPECT_EQ(d.controller().status().state, State::kForward) << "step " << t;
    }
  }
}

TEST(ControllerManoeuvre, TurnRateSetsTheUturnLength) {
  // At 2 degrees per step the U-turn takes 90 steps.
  auto p = steady(Algorithm::kBeta);
  p.turn_rate_rad = 2.0 * kPi / 180.0;
  Driver d(p, 0, 9);
  const std::int64_t e4 = reach_back(d);
  for (std::int64_t t = e4 + 1; t < e4 + 90; ++t) {
    d.tick();
    EXPECT_EQ(d.last().wheels.kind, MotionKind::kTurn) << "step " << t;
  }
  d.tick();
  expect_forward(d);
}

TEST(ControllerManoeuvre, AvoidanceOverridesBackAndTheTurnResumesWithItsRemainingSteps) {
  Driver d(steady(Algorithm::kBeta), 0, 4);
  const std::int64_t e4 = reach_back(d);
  const int dir = turn_dir(d.last().wheels);
  ASSERT_EQ(dir, 1) << "a U-turn of +180 degrees turns counter-clockwise";
  for (std::int64_t t = e4 + 1; t < e4 + 50; ++t) {
    d.tick();
    expect_turn(d, dir);
  }
  // 50 steps done. A front-left reading for 10 steps: spin away (clockwise).
  for (std::int64_t t = e4 + 50; t < e4 + 60; ++t) {
    d.tick({true, false, false});
    expect_turn(d, -1);
    EXPECT_GT(d.last().wheels.left, d.last().wheels.right);
    EXPECT_EQ(d.controller().status().state, State::kSpin);
  }
  // The U-turn resumes for its remaining 130 steps, then forward.
  for (std::int64_t t = e4 + 60; t < e4 + 190; ++t) {
    d.tick();
    expect_turn(d, dir);
    EXPECT_EQ(d.controller().status().state, State::kBack) << "step " << t;
  }
  d.tick();
  expect_forward(d);
  EXPECT_EQ(d.controller().status().state, State::kForward);
}

TEST(ControllerManoeuvre, ReversingOverridesBackAndTheTurnResumesAfterTheEscape) {
  Driver d(steady(Algorithm::kBeta), 0, 8);
  const std::int64_t e4 = reach_back(d);
  for (std::int64_t t = e4 + 1; t < e4 + 30; ++t) d.tick();
  // 30 steps done; both fronts for one step: reverse 50 steps, escape turn, then resume.
  d.tick({true, true, false});
  EXPECT_EQ(d.last().wheels.kind, MotionKind::kReverse);
  int reverse = 1;
  while (true) {
    d.tick();
    if (d.last().wheels.kind != MotionKind::kReverse) break;
    ++reverse;
    ASSERT_LT(reverse, 1000);
  }
  EXPECT_EQ(reverse, 50);
  int escape = 0;
  while (d.controller().status().state == State::kEscape) {
    EXPECT_EQ(d.last().wheels.kind, MotionKind::kTurn);
    ++escape;
    d.tick();
    ASSERT_LE(escape, 181);
  }
  EXPECT_LE(escape, 180);
  // The U-turn resumes: 150 steps left.
  int resumed = 0;
  while (d.controller().status().state == State::kBack) {
    EXPECT_EQ(d.last().wheels.kind, MotionKind::kTurn);
    EXPECT_EQ(turn_dir(d.last().wheels), 1);
    ++resumed;
    d.tick();
    ASSERT_LE(resumed, 1000);
  }
  EXPECT_EQ(resumed, 150);
  expect_forward(d);
}

// ---------------------------------------------------------------- avoidance layer

TEST(ControllerAvoidance, OneFrontSensorSpinsAwayForAsLongAsItIsSeen) {
  Driver d(steady(), 0, 1);
  d.tick();
  expect_forward(d);
  // Front-left: turn right (clockwise), the left wheel faster.
  for (int i = 0; i < 20; ++i) {
    d.tick({true, false, false});
    expect_turn(d, -1);
    EXPECT_GT(d.last().wheels.left, d.last().wheels.right);
    EXPECT_EQ(d.controller().status().state, State::kSpin);
    EXPECT_EQ(d.last().wake_mask & (kWakeIrLeft | kWakeIrRight | kWakeIrBack),
              kWakeIrLeft | kWakeIrRight | kWakeIrBack);
  }
  // Released: forward at once (a single reading turns one step, no more).
  d.tick();
  expect_forward(d);
  // Front-right: turn left, the right wheel faster.
  d.tick({false, true, false});
  expect_turn(d, 1);
  EXPECT_GT(d.last().wheels.right, d.last().wheels.left);
  d.tick();
  expect_forward(d);
  // One front sensor plus the back one: still a spin.
  d.tick({true, false, true});
  expect_turn(d, -1);
  // The back sensor alone does not avoid.
  d.tick({false, false, true});
  expect_forward(d);
}

TEST(ControllerAvoidance, AllThreeStop) {
  Driver d(steady(), 0, 1);
  for (int i = 0; i < 30; ++i) {
    d.tick({true, true, true});
    EXPECT_EQ(d.last().wheels, (Wheels{0.0, 0.0, MotionKind::kStop}));
    EXPECT_EQ(d.controller().status().state, State::kStop);
  }
  d.tick();
  expect_forward(d);
}

TEST(ControllerAvoidance, BothFrontsReverseForReverseStepsThenTurn) {
  int total_escape = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    auto p = steady();
    p.reverse_steps = 37;
    Driver d(p, 0, seed);
    d.tick();
    // Both fronts for a single step; the reverse runs its full length anyway.
    d.tick({true, true, false});
    for (int i = 0; i < 37; ++i) {
      if (i > 0) d.tick();
      EXPECT_EQ(d.last().wheels, (Wheels{-p.speed, -p.speed, MotionKind::kReverse})) << "reverse step " << i;
      EXPECT_EQ(d.controller().status().state, State::kReverse);
      EXPECT_LE(d.last().hold_until, d.last_step() + 37 - i) << "the end of the reverse must be announced";
    }
    // Then a spin to a random heading (at most half a turn either way), then forward.
    d.tick();
    int escape = 0;
    int dir = 0;
    while (d.last().wheels.kind == MotionKind::kTurn) {
      EXPECT_EQ(d.controller().status().state, State::kEscape);
      if (dir == 0) dir = turn_dir(d.last().wheels);
      EXPECT_EQ(turn_dir(d.last().wheels), dir);
      ++escape;
      d.tick();
      ASSERT_LE(escape, 181);
    }
    EXPECT_LE(escape, 180);
    total_escape += escape;
    expect_forward(d);
  }
  EXPECT_GT(total_escape, 0);
}

TEST(ControllerAvoidance, WakeMaskCoversIrAndHoldIsInTheFuture) {
  Driver d(params(Algorithm::kAlpha), 3, 11);
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> bits(0, 7);
  for (int i = 0; i < 3000; ++i) {
    const int b = i % 17 == 0 ? bits(rng) : 0;
    d.tick({(b & 1) != 0, (b & 2) != 0, (b & 4) != 0}, i % 37 == 0 ? std::vector<Message>{msg(i % 5 + 1)} : std::vector<Message>{});
    EXPECT_EQ(d.last().wake_mask & 7, 7);
    ASSERT_GT(d.last().hold_until, d.last_step());
  }
}

// ---------------------------------------------------------------- the time contract

struct ContractStats {
  int b_calls = 0;
  int broadcasts = 0;
  std::set<State> states;
};

/// Controller A is called at every step; controller B only when its hold ended
/// or a sensor of its wake mask changed, with every message buffered since its
/// previous call. They must behave identically.
void run_contract(Algorithm alg, std::uint64_t seed, int cadence, ContractStats& stats) {
  ControllerParams p = params(alg);
  p.cadence = cadence;
  p.alpha = 3;
  p.beta = 1 + static_cast<int>(seed % 2);
  const std::uint64_t ctrl_seed = 1000 + seed;
  Controller a(0, p, ctrl_seed);
  Controller b(0, p, ctrl_seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr int kSenders = 6;  // robots 1..6
  constexpr std::int64_t kStart = 250;
  constexpr std::int64_t kSteps = 8000;

  Ir base{};
  std::vector<bool> present(kSenders + 1, false);
  std::vector<Message> buffered;
  bool b_started = false;
  Decision last_b;
  Ir b_seen{};

  for (std::int64_t step = kStart; step < kStart + kSteps; ++step) {
    // Sensors: a new reading now and then, and one-step false readings.
    if (u(rng) < 0.012) {
      if (u(rng) < 0.4) {
        base = Ir{};
      } else {
        base = Ir{u(rng) < 0.5, u(rng) < 0.5, u(rng) < 0.4};
      }
    }
    Ir ir = base;
    if (u(rng) < 0.004) ir.left = !ir.left;
    if (u(rng) < 0.004) ir.right = !ir.right;
    if (u(rng) < 0.004) ir.back = !ir.back;

    // Messages: senders come and go; a present one sends about once a cadence.
    std::vector<Message> arriving;
    for (int s = 1; s <= kSenders; ++s) {
      if (u(rng) < 0.003) present[static_cast<std::size_t>(s)] = !present[static_cast<std::size_t>(s)];
      if (present[static_cast<std::size_t>(s)] && u(rng) < 1.3 / cadence) {
        Message m = msg(s, {}, static_cast<int>(step / cadence));
        for (int n = 0; n <= kSenders + 2; ++n) {
          if (n != s && u(rng) < 0.4) m.neighbours.push_back(n);
        }
        arriving.push_back(m);
      }
    }

    Observation oa;
    oa.step = step;
    oa.ir_left = ir.left;
    oa.ir_right = ir.right;
    oa.ir_back = ir.back;
    oa.heard = arriving;
    const Decision da = a.step(oa);
    ASSERT_GT(da.hold_until, step);
    stats.states.insert(a.status().state);
    if (da.broadcast) ++stats.broadcasts;
    buffered.insert(buffered.end(), arriving.begin(), arriving.end());

    const std::uint8_t m = last_b.wake_mask;
    const bool changed = ((m & kWakeIrLeft) && ir.left != b_seen.left) ||
                         ((m & kWakeIrRight) && ir.right != b_seen.right) ||
                         ((m & kWakeIrBack) && ir.back != b_seen.back);
    if (!b_started || step >= last_b.hold_until || changed) {
      b_started = true;
      Observation ob = oa;
      ob.heard = std::move(buffered);
      buffered.clear();
      last_b = b.step(ob);
      b_seen = ir;
      ++stats.b_calls;
      ASSERT_GT(last_b.hold_until, step);
      ASSERT_EQ(da.wheels, last_b.wheels) << "step " << step << " alg " << scenario::to_string(alg) << " seed " << seed;
      ASSERT_EQ(da.broadcast, last_b.broadcast) << "step " << step << " seed " << seed;
      ASSERT_EQ(a.status().state, b.status().state) << "step " << step << " seed " << seed;
      ASSERT_EQ(a.status().degree, b.status().degree) << "step " << step << " seed " << seed;
    } else {
      ASSERT_EQ(da.wheels, last_b.wheels) << "step " << step << " (B asleep) alg "
                                          << scenario::to_string(alg) << " seed " << seed
                                          << " A state " << to_string(a.status().state);
      ASSERT_FALSE(da.broadcast.has_value()) << "A broadcasts at step " << step << " while B sleeps, seed " << seed;
    }
  }
}

TEST(ControllerTimeContract, WakingOnlyAtAnnouncedEventsEqualsWakingEveryStep) {
  for (Algorithm alg : {Algorithm::kBeta, Algorithm::kAlpha, Algorithm::kBasic}) {
    ContractStats stats;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      for (int cadence : {100, 150}) {
        SCOPED_TRACE(testing::Message() << "alg " << scenario::to_string(alg) << " seed " << seed
                                        << " cadence " << cadence);
        run_contract(alg, seed, cadence, stats);
        if (HasFatalFailure()) return;
      }
    }
    // The scenario exercised every state, and B slept most of the time.
    for (State s : {State::kForward, State::kBack, State::kRandom, State::kSpin, State::kReverse,
                    State::kEscape, State::kStop}) {
      EXPECT_TRUE(stats.states.count(s)) << "state " << to_string(s) << " never reached with "
                                         << scenario::to_string(alg);
    }
    EXPECT_LT(stats.b_calls, 12 * 8000 / 4) << scenario::to_string(alg);
    EXPECT_GT(stats.broadcasts, 12 * 8000 / 160);
  }
}

}  // namespace
}  // namespace swarm::agent
