// Unit tests of the readings of the thesis as scenario keys (scenario map
// `readings:`), as the controller applies them: each non-default value changes
// what it should, and the defaults keep today's behaviour.
#include "robot_agent/core/controller.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

// ---------------------------------------------------------------- the beta test's count (figs. 4.12, 4.14)

Message listing(int sender, std::vector<int> neighbours) {
  Message m;
  m.sender = sender;
  m.neighbours = std::move(neighbours);
  return m;
}

ControllerParams beta_params(int beta, scenario::BetaCount count) {
  ControllerParams p = steady();
  p.beta = beta;
  p.readings.beta_count = count;
  return p;
}

TEST(ReadingBetaCount, Figure412TwoSharedNeighbours) {
  // A (robot 0) loses B (1); C (2) and D (3) still list B: nShared = 2.
  const auto current = test::nlist({listing(2, {0, 1, 3}), listing(3, {0, 1, 2})});
  const std::set<int> old{1, 2, 3};
  for (int beta = 0; beta <= 4; ++beta) {
    EXPECT_EQ(react(beta_params(beta, scenario::BetaCount::kShared), current, old, 3) == Reaction::kBack, beta >= 2)
        << "shared, beta " << beta << ": \"turn back only if beta is set equal or greater than two\"";
    EXPECT_EQ(react(beta_params(beta, scenario::BetaCount::kSharedPlusOne), current, old, 3) == Reaction::kBack,
              beta >= 3)
        << "shared_plus_one, beta " << beta;
  }
}

TEST(ReadingBetaCount, Figure414ACutVertexAboutToForm) {
  // A loses B; only C still lists B (C would become a cut vertex): nShared = 1.
  const auto current = test::nlist({listing(2, {0, 1}), listing(3, {0, 2})});
  const std::set<int> old{1, 2, 3};
  for (int beta = 0; beta <= 3; ++beta) {
    EXPECT_EQ(react(beta_params(beta, scenario::BetaCount::kShared), current, old, 3) == Reaction::kBack, beta >= 1)
        << "shared, beta " << beta;
    EXPECT_EQ(react(beta_params(beta, scenario::BetaCount::kSharedPlusOne), current, old, 3) == Reaction::kBack,
              beta >= 2)
        << "shared_plus_one, beta " << beta << ": \"a reaction to prevent a cutvertex providing beta >= 2\"";
  }
}

// ---------------------------------------------------------------- shared among

TEST(ReadingSharedAmong, RemainingIgnoresNewcomersLists) {
  // Lost 1; 2 remained and lists it; 4 is new this round and lists it too.
  const auto current = test::nlist({listing(2, {1}), listing(4, {1})});
  const std::set<int> old{1, 2};
  ControllerParams p = steady();
  p.beta = 1;
  EXPECT_EQ(react(p, current, old, 2), Reaction::kNone) << "current: nShared 2 > 1 (and k 2 = lastK 2)";
  p.readings.shared_among = scenario::SharedAmong::kRemaining;
  EXPECT_EQ(react(p, current, old, 2), Reaction::kBack) << "remaining: nShared 1 <= 1";
}

// ---------------------------------------------------------------- neighbour map

TEST(ReadingNeighbourMap, PersistentCountsTheListsOfNeighboursUnheardThisRound) {
  // Last round 5, 6 and 9 all heard each other; this round only 5 is heard (6's and 9's messages lost).
  const auto current = test::nlist({listing(5, {6, 9})});
  const auto remembered = test::nlist({listing(6, {5, 9}), listing(9, {5, 6})});
  const std::set<int> old{5, 6, 9};
  ControllerParams p = steady();
  p.beta = 1;
  RoundContext ctx;
  ctx.remembered = &remembered;
  EXPECT_EQ(react(p, current, old, 3, ctx), Reaction::kBack) << "round: 6 and 9 have nShared 1 each";
  p.readings.neighbour_map = scenario::NeighbourMap::kPersistent;
  EXPECT_EQ(react(p, current, old, 3, ctx), Reaction::kNone) << "persistent: nShared 2 each";
}

TEST(ReadingNeighbourMap, TheControllerRemembersTheLastLists) {
  for (auto map : {scenario::NeighbourMap::kRound, scenario::NeighbourMap::kPersistent}) {
    ControllerParams p = steady();
    p.beta = 1;
    p.readings.neighbour_map = map;
    Stepper st(p, 3);
    const std::vector<Message> all{listing(5, {0, 6, 9}), listing(6, {0, 5, 9}), listing(9, {0, 5, 6})};
    st.round();
    st.round(all);
    st.round(all);
    st.round(all);
    ASSERT_EQ(st.state(), State::kForward);
    st.round({listing(5, {0, 6, 9})});
    EXPECT_EQ(st.state(), map == scenario::NeighbourMap::kRound ? State::kBack : State::kForward);
  }
}

// ---------------------------------------------------------------- random turn

TEST(ReadingRandomTurn, DegreeRiseNewIdReappearingId) {
  // This round: 2 and 3; last round 2 and 4; 3 was heard before (ever_heard), 4 lost but well shared.
  const auto current = test::nlist({listing(2, {4, 3}), listing(3, {4, 2})});
  const std::set<int> old{2, 4};
  std::set<int> ever{2, 3, 4};
  RoundContext ctx;
  ctx.ever_heard = &ever;
  ControllerParams p = steady();
  p.beta = 1;
  EXPECT_EQ(react(p, current, old, 2, ctx), Reaction::kNone) << "degree_rise: k 2 = lastK 2";
  p.readings.random_turn = scenario::RandomTurn::kReappearingId;
  EXPECT_EQ(react(p, current, old, 2, ctx), Reaction::kRandom) << "3 is not in the last list";
  p.readings.random_turn = scenario::RandomTurn::kNewId;
  EXPECT_EQ(react(p, current, old, 2, ctx), Reaction::kNone) << "3 was heard before";
  ever.erase(3);
  EXPECT_EQ(react(p, current, old, 2, ctx), Reaction::kRandom) << "3 never heard before";
}

TEST(ReadingRandomTurn, AfterBackOnlyAReconnectingRobotTurnsAtRandom) {
  ControllerParams p = steady();
  p.beta = 1;
  p.readings.random_turn = scenario::RandomTurn::kAfterBack;
  const auto current = test::nlist({listing(2, {3}), listing(3, {2})});
  const std::set<int> old{2};
  RoundContext ctx;
  EXPECT_EQ(react(p, current, old, 1, ctx), Reaction::kNone) << "k rose, but no BACK before";
  ctx.reconnecting = true;
  EXPECT_EQ(react(p, current, old, 1, ctx), Reaction::kRandom);
  // Through the controller: a robot heard, then a newcomer, turns only after a BACK.
  Stepper st(p, 6);
  st.round();
  st.round({msg(5)});
  EXPECT_EQ(st.state(), State::kForward) << "5 appeared without a BACK before: no RANDOM";
  st.round();  // 5 lost, unshared: BACK
  EXPECT_EQ(st.state(), State::kBack);
  st.until(st.now() + 200);  // the U-turn is over
  st.round({msg(5)});
  EXPECT_EQ(st.state(), State::kRandom) << "reconnected after a BACK";
}

// ---------------------------------------------------------------- timeout in steps

TEST(ReadingTimeoutSteps, ANeighbourStaysListedUntilUnheardForTheTimeout) {
  ControllerParams p = steady();
  p.beta = 1;
  p.readings.timeout_steps = 150;
  for (int late : {1, 99}) {
    Stepper st(p, 4);
    const std::int64_t e0 = st.round();
    // Robot 5 heard `late` steps into each of four rounds (ends at e0 + 100, ..., e0 + 400).
    for (int r = 0; r < 4; ++r) {
      st.until(e0 + 100 * r + late);
      st.tick(false, {msg(5)});
    }
    const std::int64_t last = e0 + 300 + late;
    st.until(e0 + 401);
    EXPECT_EQ(st.state(), State::kForward) << "late " << late << ": listed at e0 + 400, unheard for " << e0 + 400 - last;
    // The timer counts from the step the message arrived: unheard for more than 150 steps at the
    // round end at e0 + 500 when it came early in its round (199 steps), not when it came late (101).
    st.until(e0 + 501);
    EXPECT_EQ(st.state(), late == 1 ? State::kBack : State::kForward) << "late " << late;
    st.until(e0 + 601);
    EXPECT_EQ(st.state(), State::kBack) << "late " << late << ": unheard for " << e0 + 600 - last << " steps";
  }
}

TEST(ReadingTimeoutSteps, MessagesCountFromTheirSentStepHoweverLateTheyAreHandedOver) {
  // Waking at every step or only at round ends gives the same decisions (controller.hpp's
  // time contract): robot 5's messages, sent 1 step into each round, handed over either
  // at once or only at the round's end (stamped with their sent step).
  ControllerParams p = steady();
  p.beta = 1;
  p.readings.timeout_steps = 150;
  std::vector<State> states[2];
  for (int batched = 0; batched < 2; ++batched) {
    Stepper st(p, 4);
    const std::int64_t e0 = st.round();
    for (int r = 0; r < 4; ++r) {
      Message m = msg(5);
      m.sent_step = e0 + 100 * r + 1;
      st.until(batched ? e0 + 100 * (r + 1) : m.sent_step);
      st.tick(false, {m});
    }
    st.until(e0 + 401);
    for (std::int64_t t = e0 + 401; t < e0 + 700; ++t) {
      st.tick();
      states[batched].push_back(st.state());
    }
    EXPECT_NE(std::count(states[batched].begin(), states[batched].end(), State::kBack), 0) << "lost at e0 + 500";
  }
  EXPECT_EQ(states[0], states[1]);
}

// ---------------------------------------------------------------- spin

TEST(ReadingSpin, ArcKeepsTheTurnRateWhileGoingForward) {
  ControllerParams p = steady();
  Stepper on_spot(p, 1);
  on_spot.tick();
  const Wheels a = on_spot.tick(true).wheels;
  EXPECT_EQ(on_spot.state(), State::kSpin);
  EXPECT_NEAR(a.left + a.right, 0.0, 1e-12) << "on the spot";
  p.readings.spin = scenario::Spin::kArc;
  Stepper arc(p, 1);
  arc.tick();
  const Wheels b = arc.tick(true).wheels;
  EXPECT_EQ(arc.state(), State::kSpin);
  EXPECT_NEAR((b.left + b.right) / 2.0, p.speed, 1e-12) << "forward at speed";
  EXPECT_NEAR(b.right - b.left, a.right - a.left, 1e-12) << "the same turn rate, away from the left";
  EXPECT_LT(b.right, b.left) << "an obstacle on the left turns it right";
}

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
