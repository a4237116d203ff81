// Unit tests of the robot SDK (robot_agent/sdk/swarm_sdk.hpp) without DDS: the
// Context's program arguments and motion helpers, and the example controller
// (robot_agent/examples/neighbour_keeper.hpp): its rule, its avoidance, and the
// time contract the world relies on in lockstep (waking it at every step gives
// the same decisions as waking it only when it asks to be woken).
#include "robot_agent/examples/neighbour_keeper.hpp"
#include "robot_agent/sdk/swarm_sdk.hpp"
#include "common/numbers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace swarm::sdk {
namespace {

using swarm::kPi;

scenario::Scenario ten() {
  scenario::Scenario s;
  s.robots = 10;
  return s;
}

std::string bad_argument(const std::vector<std::string>& args) {
  const auto s = ten();
  try {
    Context c(0, s, 1, args);
    c.integer("k", 0);
    c.number("wander", 0);
    c.text("name", "x");
    c.flag("verbose");
  } catch (const BadArgument& e) {
    return e.what();
  }
  return {};
}

TEST(SdkContext, ReadsTheProgramsOwnArguments) {
  const auto s = ten();
  const Context c(3, s, 77, {"--k", "4", "--wander=0.25", "--name", "west", "--verbose", "--offset", "-2"});
  EXPECT_EQ(c.id(), 3);
  EXPECT_EQ(c.seed(), 77u);
  EXPECT_EQ(c.robots(), 10);
  EXPECT_EQ(c.integer("k", 3), 4);
  EXPECT_DOUBLE_EQ(c.number("wander", 0.1), 0.25);
  EXPECT_EQ(c.text("name", "east"), "west");
  EXPECT_TRUE(c.flag("verbose"));
  EXPECT_EQ(c.integer("offset", 0), -2) << "a negative number is a value, not an option";
  EXPECT_EQ(c.integer("absent", 9), 9);
  EXPECT_FALSE(c.flag("quiet"));
  EXPECT_TRUE(c.unused().empty());
  const Context d(0, s, 1, {"--k", "4", "--extra", "1"});
  d.integer("k", 0);
  EXPECT_EQ(d.unused(), std::vector<std::string>{"--extra"});
}

TEST(SdkContext, BadArgumentsAreOneLineNamingThem) {
  EXPECT_EQ(bad_argument({"--k", "four"}), "--k: value 'four': expected an integer");
  EXPECT_EQ(bad_argument({"--wander", "1e999"}), "--wander: value '1e999': expected a number");
  EXPECT_EQ(bad_argument({"--verbose=maybe"}), "--verbose: value 'maybe': expected true or false");
  EXPECT_EQ(bad_argument({"--name"}), "--name: no value");
  EXPECT_EQ(bad_argument({"k", "4"}), "argument 'k': expected --name value, --name=value or --name");
  EXPECT_EQ(bad_argument({"--k", "1", "--k", "2"}), "--k: given twice");
  EXPECT_EQ(bad_argument({"--=3"}), "argument '--=3': no name");
}

TEST(SdkContext, MotionHelpersMoveAsTheBuiltInController) {
  auto s = ten();
  s.speed = 0.02;
  s.turn_rate_deg = 2.0;
  s.body_radius = 2.5;
  const Context c(0, s, 1, {});
  const double w = 2.0 * kPi / 180.0 * 2.5;  // turn rate x wheelbase / 2
  EXPECT_EQ(c.forward(), (Wheels{0.02, 0.02, MotionKind::kForward}));
  EXPECT_EQ(c.forward(0.5), (Wheels{0.01, 0.01, MotionKind::kForward}));
  const Wheels ccw = c.turn(1), cw = c.turn(-1);
  EXPECT_NEAR(ccw.left, -w, 1e-15);
  EXPECT_NEAR(ccw.right, w, 1e-15);
  EXPECT_EQ(ccw.kind, MotionKind::kTurn);
  EXPECT_NEAR(cw.left, w, 1e-15);
  EXPECT_EQ(c.reverse(), (Wheels{-0.02, -0.02, MotionKind::kReverse}));
  EXPECT_EQ(c.stop(), (Wheels{0.0, 0.0, MotionKind::kStop}));
  EXPECT_EQ(c.turn_steps(kPi), 90);
  EXPECT_EQ(c.turn_steps(-kPi / 2), 45);

  // The same wheels as robot_agent/core's controller: its first decision goes forward.
  agent::Controller builtin(0, agent::ControllerParams::from(s), 1);
  EXPECT_EQ(builtin.step(Observation{}).wheels, c.forward());
}

// ---------------------------------------------------------------- the example

Message from(int sender) {
  Message m;
  m.sender = sender;
  return m;
}

Observation at(std::int64_t step, std::vector<int> senders = {}) {
  Observation o;
  o.step = step;
  for (int j : senders) o.heard.push_back(from(j));
  return o;
}

TEST(NeighbourKeeper, BroadcastsEachRoundAndTurnsBackWhenItsCountDropsBelowTheTarget) {
  const auto s = ten();  // cadence 100, turn rate 1 degree a step
  const Context c(5, s, 42, {"--k", "3", "--wander", "0"});
  examples::NeighbourKeeper robot(c);
  Decision d = robot.step(at(0));
  EXPECT_EQ(d.wheels, c.forward());
  EXPECT_FALSE(d.broadcast);
  EXPECT_GE(d.hold_until, 1);
  EXPECT_LE(d.hold_until, 100) << "the first round ends within a cadence";
  EXPECT_EQ(d.wake_mask, kWakeIrLeft | kWakeIrRight);
  // Round 1: four robots heard (and itself, which does not count).
  std::int64_t t = d.hold_until;
  d = robot.step(at(t, {1, 2, 3, 4, 5}));
  ASSERT_TRUE(d.broadcast);
  EXPECT_EQ(d.broadcast->sender, 5);
  EXPECT_EQ(d.broadcast->round, 0);
  EXPECT_EQ(d.broadcast->neighbours, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(d.wheels, c.forward()) << "4 >= 3: no reason to turn";
  EXPECT_EQ(d.hold_until, t + 100);
  EXPECT_EQ(robot.status().degree, 4);
  EXPECT_EQ(robot.status().beta, 3.0);
  // Round 2: two heard, fewer than the target and fewer than before: back.
  t = d.hold_until;
  d = robot.step(at(t, {1, 2}));
  ASSERT_TRUE(d.broadcast);
  EXPECT_EQ(d.broadcast->neighbours, (std::vector<int>{1, 2}));
  EXPECT_EQ(d.wheels, c.turn(1));
  EXPECT_EQ(robot.status().state, State::kBack);
  EXPECT_EQ(d.hold_until, t + 100) << "a U-turn (180 steps) outlasts the round";
  // Round 3: two again, not fewer: the U-turn goes on; no new one.
  t = d.hold_until;
  d = robot.step(at(t, {1, 2}));
  EXPECT_EQ(robot.status().state, State::kBack);
  EXPECT_EQ(d.hold_until, t - 100 + 180) << "held until the U-turn ends";
  t = d.hold_until;
  d = robot.step(at(t));
  EXPECT_EQ(d.wheels, c.forward());
  EXPECT_EQ(robot.status().state, State::kForward);
}

TEST(NeighbourKeeper, WandersWithEnoughNeighboursAndSpinsAwayFromWhatItsFrontSensorsSee) {
  const auto s = ten();
  const Context c(0, s, 7, {"--k", "1", "--wander", "1"});
  examples::NeighbourKeeper robot(c);
  std::int64_t t = robot.step(at(0)).hold_until;
  const Decision d = robot.step(at(t, {3}));
  EXPECT_EQ(robot.status().state, State::kRandom) << "k >= target and wander 1: a random heading every round";
  EXPECT_EQ(d.wheels.kind, MotionKind::kTurn);
  EXPECT_LE(d.hold_until, t + 180);
  Observation o = at(t + 1);
  o.ir_left = true;
  const Decision spin = robot.step(o);
  EXPECT_EQ(spin.wheels, c.turn(-1)) << "something on the left: spin clockwise";
  EXPECT_EQ(robot.status().state, State::kSpin);
  o = at(t + 2);
  o.ir_right = true;
  EXPECT_EQ(robot.step(o).wheels, c.turn(1));
  EXPECT_EQ(robot.step(at(t + 3)).wheels, c.forward()) << "clear again: the wander was abandoned";
}

TEST(NeighbourKeeper, RefusesAnOutOfRangeTarget) {
  const auto s = ten();
  EXPECT_THROW(examples::NeighbourKeeper(Context(0, s, 1, {"--k", "10"})), BadArgument);
  EXPECT_THROW(examples::NeighbourKeeper(Context(0, s, 1, {"--wander", "-0.5"})), BadArgument);
}

TEST(NeighbourKeeper, WakingAtEveryStepEqualsWakingOnlyWhenAsked) {
  // Robot A is called at every step with what arrived at that step; robot B only
  // at its hold_until or when an IR sensor in its wake mask changes, with
  // everything that arrived since its last call (as the lockstep world does).
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const auto s = ten();
    const Context c(4, s, seed, {"--k", "3", "--wander", "0.3"});
    examples::NeighbourKeeper a(c), b(c);
    std::mt19937 world(static_cast<unsigned>(seed));
    std::vector<Message> pending;
    Decision da, db;
    bool ir = false, b_ir = false;
    std::int64_t b_calls = 0;
    for (std::int64_t t = 0; t < 5000; ++t) {
      std::vector<Message> now;
      if (world() % 25 == 0) now.push_back(from(static_cast<int>(world() % 10)));
      if (world() % 400 == 0) ir = !ir;
      Observation oa = at(t);
      oa.heard = now;
      oa.ir_left = ir;
      da = a.step(oa);
      pending.insert(pending.end(), now.begin(), now.end());
      if (t == 0 || t >= db.hold_until || ir != b_ir) {
        Observation ob = at(t);
        ob.heard.swap(pending);
        pending.clear();
        ob.ir_left = b_ir = ir;
        db = b.step(ob);
        ++b_calls;
        EXPECT_EQ(da.wheels, db.wheels) << "at " << t;
        EXPECT_EQ(da.broadcast, db.broadcast) << "at " << t;
        EXPECT_EQ(da.hold_until, db.hold_until) << "at " << t;
      } else {
        EXPECT_EQ(da.wheels, db.wheels) << "B holds its wheels at " << t;
        EXPECT_FALSE(da.broadcast) << "A broadcasts only when B is woken, at " << t;
      }
      EXPECT_EQ(a.status().state, b.status().state) << "at " << t;
      EXPECT_EQ(a.status().degree, b.status().degree) << "at " << t;
    }
    EXPECT_LT(b_calls, 500) << "B is woken far less often than every step";
  }
}

// ---------------------------------------------------------------- the scenario key

TEST(AgentCommand, IsAStringOrAListAndRoundTrips) {
  EXPECT_EQ(scenario::Scenario{}.agent_command, std::vector<std::string>{"robot_agent"});
  const auto words = scenario::load_text("agent_command: neighbour_keeper  --k 4\n", "a.yaml");
  EXPECT_EQ(words.agent_command, (std::vector<std::string>{"neighbour_keeper", "--k", "4"}));
  const auto list = scenario::load_text("agent_command: [my robot, --name, 'two words', 0.5]\n", "b.yaml");
  EXPECT_EQ(list.agent_command, (std::vector<std::string>{"my robot", "--name", "two words", "0.5"}));
  EXPECT_EQ(scenario::load_text(scenario::to_yaml(list), "c.yaml").agent_command, list.agent_command);
  // A relative path is made absolute against the current folder; a bare name stays a name.
  const auto rel = scenario::load_text("agent_command: [./bin/../bin/robot, --x]\n", "d.yaml");
  EXPECT_EQ(rel.agent_command.front(), (std::filesystem::current_path() / "bin/robot").string());
  EXPECT_EQ(scenario::load_text(scenario::to_yaml(rel), "e.yaml").agent_command, rel.agent_command);
}

TEST(AgentCommand, BadValuesAreOneLineNamingTheKey) {
  for (const char* bad : {"agent_command: []\n", "agent_command: ''\n", "agent_command: {a: 1}\n",
                          "agent_command: [robot, [1]]\n", "agent_command: [robot, '']\n", "agent_command: ~\n"}) {
    try {
      scenario::load_text(bad, "bad.yaml");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const scenario::ScenarioError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_EQ(m.rfind("bad.yaml: key 'agent_command", 0), 0u) << m;
    }
  }
}

}  // namespace
}  // namespace swarm::sdk
