// Unit tests of the readings of the thesis as scenario keys (scenario map
// `readings:`), as the controller applies them: each non-default value changes
// what it should, and the defaults keep today's behaviour.
#include "robot_agent/core/controller.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <vector>

#include "common/numbers.hpp"

namespace swarm::agent {
namespace {

using scenario::Algorithm;
using test::steady;

Message msg(int sender) {
  Message m;
  m.sender = sender;
  return m;
}

/// Calls a controller at every step from 0.
class Stepper {
 public:
  Stepper(ControllerParams p, std::uint64_t seed) : c_(0, p, seed) {}

  const Decision& tick(bool ir_left = false, std::vector<Message> heard = {}) {
    Observation o;
    o.step = now_++;
    o.ir_left = ir_left;
    o.heard = std::move(heard);
    last_ = c_.step(o);
    return last_;
  }
  /// Ticks until a broadcast (messages at the first tick); returns its step.
  std::int64_t round(std::vector<Message> at_start = {}) {
    for (int i = 0; i < 1000; ++i) {
      tick(false, i == 0 ? at_start : std::vector<Message>{});
      if (last_.broadcast) return now_ - 1;
    }
    ADD_FAILURE() << "no broadcast";
    return -1;
  }
  /// Ticks up to (not including) step t.
  void until(std::int64_t t) {
    while (now_ < t) tick();
  }
  State state() const { return c_.status().state; }
  const Decision& last() const { return last_; }
  std::int64_t now() const { return now_; }

 private:
  Controller c_;
  Decision last_;
  std::int64_t now_ = 0;
};

int turn_dir(const Wheels& w) { return w.right > w.left ? 1 : -1; }

/// Rounds 1-3 hear robot 5 (round 1: RANDOM, over by round 4); returns the
/// end of round 3. The caller decides what round 4 hears.
std::int64_t hear_robot_5_for_three_rounds(Stepper& st) {
  st.round();
  st.round({msg(5)});
  st.round({msg(5)});
  const std::int64_t e3 = st.round({msg(5)});
  EXPECT_EQ(st.state(), State::kForward) << "the RANDOM turn should be over";
  return e3;
}

// ---------------------------------------------------------------- back_turn

/// The turning direction of the BACK that losing robot 5 triggers.
int back_dir(const ControllerParams& p, std::uint64_t seed) {
  Stepper st(p, seed);
  hear_robot_5_for_three_rounds(st);
  st.round();  // robot 5 lost: BACK
  EXPECT_EQ(st.state(), State::kBack);
  EXPECT_EQ(st.last().wheels.kind, MotionKind::kTurn);
  return turn_dir(st.last().wheels);
}

TEST(ReadingBackTurn, CcwByDefaultEitherSideWhenRandom) {
  ControllerParams p = steady(Algorithm::kBeta);
  ASSERT_EQ(p.readings.back_turn, scenario::BackTurn::kCcw);
  std::set<int> ccw, random;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) ccw.insert(back_dir(p, seed));
  p.readings.back_turn = scenario::BackTurn::kRandom;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) random.insert(back_dir(p, seed));
  EXPECT_EQ(ccw, (std::set<int>{1}));
  EXPECT_EQ(random, (std::set<int>{-1, 1})) << "16 seeds should draw both sides";
}

TEST(ReadingBackTurn, RandomSideStillTurns180Degrees) {
  ControllerParams p = steady(Algorithm::kBeta);
  p.readings.back_turn = scenario::BackTurn::kRandom;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Stepper st(p, seed);
    hear_robot_5_for_three_rounds(st);
    const std::int64_t e4 = st.round();
    const int dir = turn_dir(st.last().wheels);
    int turning = 1;
    while (st.now() < e4 + 400) {
      st.tick();
      if (st.last().wheels.kind != MotionKind::kTurn) break;
      EXPECT_EQ(turn_dir(st.last().wheels), dir);
      ++turning;
    }
    EXPECT_EQ(turning, 180) << "seed " << seed;
  }
}

// ---------------------------------------------------------------- spin_discards_decision

/// Round 4 (robot 5 lost: BACK) ends while the front-left sensor reads; then
/// the sensor clears. Returns the state and turning direction just after.
std::pair<State, MotionKind> after_spin_at_round_end(bool discards, std::uint64_t seed) {
  ControllerParams p = steady(Algorithm::kBeta);
  p.readings.spin_discards_decision = discards;
  Stepper st(p, seed);
  const std::int64_t e3 = hear_robot_5_for_three_rounds(st);
  st.until(e3 + 100);
  st.tick(true);  // the round ends during a spin
  EXPECT_TRUE(st.last().broadcast.has_value());
  EXPECT_EQ(st.state(), State::kSpin);
  st.tick();
  return {st.state(), st.last().wheels.kind};
}

TEST(ReadingSpinDiscardsDecision, TrueDropsTheRoundsDecisionFalseRunsItAfterTheSpin) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto dropped = after_spin_at_round_end(true, seed);
    EXPECT_EQ(dropped.first, State::kForward);
    EXPECT_EQ(dropped.second, MotionKind::kForward);
    const auto kept = after_spin_at_round_end(false, seed);
    EXPECT_EQ(kept.first, State::kBack);
    EXPECT_EQ(kept.second, MotionKind::kTurn);
  }
}

TEST(ReadingSpinDiscardsDecision, AKeptBackRunsItsFull180StepsAfterTheSpin) {
  ControllerParams p = steady(Algorithm::kBeta);
  p.readings.spin_discards_decision = false;
  Stepper st(p, 4);
  const std::int64_t e3 = hear_robot_5_for_three_rounds(st);
  st.until(e3 + 100);
  for (int i = 0; i < 5; ++i) st.tick(true);  // 5 steps of spin, the round ends at the first
  int turning = 0;
  while (st.now() < e3 + 400) {
    st.tick();
    if (st.state() != State::kBack) break;
    EXPECT_EQ(turn_dir(st.last().wheels), 1);
    ++turning;
  }
  EXPECT_EQ(turning, 180);
}

// ---------------------------------------------------------------- lost_after_rounds

TEST(ReadingLostAfterRounds, OneMissedRoundIsALossByDefaultTwoWithTwo) {
  for (int k : {1, 2, 3}) {
    ControllerParams p = steady(Algorithm::kBeta);
    p.readings.lost_after_rounds = k;
    Stepper st(p, 5);
    hear_robot_5_for_three_rounds(st);
    int back_at = 0;
    for (int missed = 1; missed <= 4 && back_at == 0; ++missed) {
      st.round();
      if (st.state() == State::kBack) back_at = missed;
    }
    EXPECT_EQ(back_at, k) << "lost_after_rounds " << k;
  }
}

TEST(ReadingLostAfterRounds, ANeighbourHeardAgainInTimeIsNotLost) {
  ControllerParams p = steady(Algorithm::kBasic);  // basic: BACK on any loss
  p.readings.lost_after_rounds = 2;
  Stepper st(p, 6);
  hear_robot_5_for_three_rounds(st);
  for (int i = 0; i < 4; ++i) {
    st.round();          // missed once
    EXPECT_NE(st.state(), State::kBack) << "cycle " << i;
    st.round({msg(5)});  // heard again: neither lost nor new (basic: no RANDOM)
    EXPECT_EQ(st.state(), State::kForward) << "cycle " << i;
  }
  p.readings.lost_after_rounds = 1;
  Stepper one(p, 6);
  hear_robot_5_for_three_rounds(one);
  one.round();
  EXPECT_EQ(one.state(), State::kBack);
}

// ---------------------------------------------------------------- clock perturbation

TEST(ReadingClockPerturbation, ShareAndStepsShapeTheRoundLengths) {
  auto lengths = [](double share, int steps) {
    ControllerParams p = steady(Algorithm::kBeta);
    p.clock.probability = share;
    p.clock.max_steps = steps;
    Stepper st(p, 7);
    std::set<std::int64_t> out;
    std::int64_t prev = st.round();
    for (int i = 0; i < 200; ++i) {
      const std::int64_t e = st.round();
      out.insert(e - prev);
      prev = e;
    }
    return out;
  };
  EXPECT_EQ(lengths(0.0, 10), (std::set<std::int64_t>{100}));
  const auto all = lengths(1.0, 3);
  EXPECT_EQ(all, (std::set<std::int64_t>{97, 98, 99, 100, 101, 102, 103}));
  const auto some = lengths(0.1, 10);
  EXPECT_TRUE(some.count(100));
  EXPECT_GT(some.size(), 3u);
  EXPECT_GE(*some.begin(), 90);
  EXPECT_LE(*some.rbegin(), 110);
}

// ---------------------------------------------------------------- defaults

TEST(Readings, ControllerParamsDefaultsAreTheScenarioDefaults) {
  const ControllerParams d;
  const ControllerParams f = ControllerParams::from(scenario::Scenario{});
  EXPECT_EQ(d.algorithm, f.algorithm);
  EXPECT_EQ(d.alpha, f.alpha);
  EXPECT_EQ(d.beta, f.beta);
  EXPECT_EQ(d.cadence, f.cadence);
  EXPECT_EQ(d.speed, f.speed);
  EXPECT_EQ(d.turn_rate_rad, f.turn_rate_rad);
  EXPECT_EQ(d.reverse_steps, f.reverse_steps);
  EXPECT_EQ(d.wheelbase, f.wheelbase);
  EXPECT_EQ(d.clock.probability, f.clock.probability);
  EXPECT_EQ(d.clock.max_steps, f.clock.max_steps);
  EXPECT_EQ(d.group_betas, f.group_betas);
  EXPECT_EQ(d.beta_matrix, f.beta_matrix);
  EXPECT_EQ(d.speed_ratio, f.speed_ratio);
  EXPECT_EQ(d.readings.back_turn, f.readings.back_turn);
  EXPECT_EQ(d.readings.spin_discards_decision, f.readings.spin_discards_decision);
  EXPECT_EQ(d.readings.lost_after_rounds, f.readings.lost_after_rounds);
  EXPECT_EQ(d.turn_rate_rad, kPi / 180.0);
}

TEST(Readings, FromValidatesAScenarioBuiltInCode) {
  scenario::Scenario s;
  s.readings.lost_after_rounds = 0;
  try {
    (void)ControllerParams::from(s);
    ADD_FAILURE() << "expected a ScenarioError";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              "(scenario): key 'readings.lost_after_rounds': value '0': out of range [1, 1000]");
  }
  s = scenario::Scenario{};
  s.cadence = 0;
  EXPECT_THROW((void)ControllerParams::from(s), scenario::ScenarioError);
}

}  // namespace
}  // namespace swarm::agent
