// Unit tests of the world's protocol with its agents (world_server/core/stepper.hpp):
// membership, lease lapses, freezes, restarts, start-up, the lockstep barrier,
// answer timeouts and the realtime schedule, driven with hand-made hellos,
// commands, exits and a hand-made clock (seconds), no DDS and no sleeping.
#include "world_server/core/stepper.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "fixtures.hpp"

namespace swarm::world {
namespace {

using Action = ProcessOrder::Action;
using Verdict = Stepper::HelloVerdict;
using scenario::Fault;
using scenario::FaultKind;
using test::drive;

ParticipantId who(int k) {
  ParticipantId p{};
  p[0] = static_cast<unsigned char>(k + 1);
  p[15] = 0x5a;
  return p;
}

/// Robot `robot`'s hello from process `pid` of participant `who(writer)`.
Hello hello(int robot, long pid, int writer, const std::string& host = "here") {
  Hello h{robot, pid, host, who(writer), "r"};
  h.partition += std::to_string(robot);  // appended: GCC 12 warns falsely (-Wrestrict) about "r" + ...
  return h;
}

scenario::Fault process_fault(FaultKind k, std::int64_t at, int robot, std::optional<std::int64_t> duration = {}) {
  Fault f;
  f.kind = k;
  f.at = at;
  f.duration = duration;
  f.id = std::string(fault_kind_name(k)) + "-t";
  f.yaml = std::string("{kind: ") + fault_kind_name(k) + "}";
  f.robots.all = false;
  f.robots.ids = {robot};
  return f;
}

/// A run of `n` robots standing still in a row, every one woken at every
/// step; processes "here" run while their PID is in `running`.
struct Rig {
  explicit Rig(int n = 3, scenario::Mode mode = scenario::Mode::kLockstep, int shard_size = 128)
      : s(make_scenario(n, mode)),
        world(s),
        core(world, s, shard_size,
             StepperOptions{"here", [this](long pid) { return running.count(pid) != 0; }, true, 10.0, 30.0, 60.0}, 0.0) {}

  static scenario::Scenario make_scenario(int n, scenario::Mode mode) {
    std::vector<std::array<double, 3>> poses;
    for (int i = 0; i < n; ++i) poses.push_back({6.0 * i, 0.0, 0.0});
    scenario::Scenario sc = test::placed(poses);
    sc.mode = mode;
    sc.speed = 0.0;
    sc.wake_every_step = true;
    sc.answer_timeout = 5.0;
    return sc;
  }

  /// Every robot says hello from a local process (PID 100 + i) and reads its frames; the run starts.
  void start(double now_s = 1.0) {
    for (int i = 0; i < world.size(); ++i) {
      EXPECT_EQ(core.on_hello(0, hello(i, 100 + i, i)), Verdict::kJoined);
      running.insert(100 + i);
    }
    ASSERT_EQ(core.startup(now_s, reads(), Peers{true, 1}).state, Stepper::Startup::kStarted);
  }
  std::vector<char> reads() const { return std::vector<char>(static_cast<std::size_t>(world.size()), 1); }

  /// Robot answers the current step from its own process.
  void answer(int robot, int writer = -1) {
    core.on_command(0, drive(robot, world.step(), 0.0, 0.0, world.step() + 1),
                    [&] { return who(writer < 0 ? robot : writer); });
  }

  /// One whole lockstep step at `now_s`, every due robot but `silent` answering.
  void lockstep_step(double now_s, const std::set<int>& silent = {}) {
    EXPECT_TRUE(core.begin_step(now_s).empty());
    for (int i : core.wake_due(now_s)) {
      if (!silent.count(i)) answer(i);
    }
    ASSERT_TRUE(core.barrier_done());
    core.finish_barrier();
    core.advance();
  }

  /// Events of `kind` recorded for `robot` so far (drained into `events`).
  int count(const std::string& kind, int robot = -1) {
    for (auto& e : world.drain_events()) events.push_back(e);
    return static_cast<int>(std::count_if(events.begin(), events.end(), [&](const Event& e) {
      return e.kind == kind && (robot < 0 || e.robot == robot);
    }));
  }

  std::set<long> running;
  scenario::Scenario s;
  World world;
  Stepper core;
  std::vector<Event> events;
};

// ------------------------------------------------------------------ start-up

TEST(Stepper, StartsOnceEveryRobotReadsItsFramesAndThePeersListen) {
  Rig r;
  for (int i = 0; i < 3; ++i) r.core.on_hello(0, hello(i, 100 + i, i));
  auto reads = r.reads();
  reads[2] = 0;
  EXPECT_EQ(r.core.startup(1.0, reads, Peers{true, 1}).state, Stepper::Startup::kWaiting);
  EXPECT_EQ(r.core.startup(1.0, r.reads(), Peers{true, 0}).state, Stepper::Startup::kWaiting);  // no launcher
  EXPECT_EQ(r.core.startup(1.0, r.reads(), Peers{false, 1}).state, Stepper::Startup::kWaiting);  // no monitor
  EXPECT_EQ(r.core.startup(1.0, r.reads(), Peers{true, 1}).state, Stepper::Startup::kStarted);
  EXPECT_EQ(r.count("run_started"), 1);
  EXPECT_EQ(r.count("agent_joined"), 3);
  EXPECT_TRUE(r.core.seed_determined());
}

TEST(Stepper, ARobotWhoseProcessExitsDuringStartUpIsLostAtStepZeroAndTheRunStartsWithoutIt) {
  Rig r;
  r.core.on_hello(0, hello(0, 100, 0));
  r.core.on_hello(0, hello(1, 101, 1));
  r.core.on_exit(ProcessExit{1, 999, 1});  // not the process that said hello: stale
  r.core.on_exit(ProcessExit{2, 102, 1});  // no hello yet: trusted
  r.core.on_exit(ProcessExit{7, 107, 1});  // not in the run
  EXPECT_EQ(r.core.given_up(), 1);
  EXPECT_FALSE(r.world.alive(2));
  EXPECT_TRUE(r.world.alive(1));
  auto reads = r.reads();
  reads[2] = 0;  // it never will
  EXPECT_EQ(r.core.startup(1.0, reads, Peers{true, 1}).state, Stepper::Startup::kStarted);
  ASSERT_EQ(r.count("robot_lost"), 1);
  EXPECT_EQ(r.events[2].kind, "robot_lost");  // after the two joins, before run_started
  EXPECT_EQ(r.events[2].step, 0);
  EXPECT_EQ(r.events[2].detail, "agent process (pid 102) exited with code 1 before the run started");
  EXPECT_EQ(r.events[3].kind, "run_started");
  EXPECT_FALSE(r.core.seed_determined());
}

TEST(Stepper, RobotsNotReadyByTheStartUpTimeoutAreKilledAndLost) {
  Rig r;
  r.core.on_hello(0, hello(0, 100, 0));
  r.core.on_hello(0, hello(1, 101, 1));
  auto reads = r.reads();
  reads[2] = 0;
  EXPECT_EQ(r.core.startup(9.9, reads, Peers{true, 1}).state, Stepper::Startup::kWaiting);
  const auto st = r.core.startup(10.1, reads, Peers{true, 1});
  EXPECT_EQ(st.state, Stepper::Startup::kStarted);
  EXPECT_EQ(st.orders, (std::vector<ProcessOrder>{{2, Action::kKill}}));
  EXPECT_EQ(r.count("robot_lost", 2), 1);
  EXPECT_EQ(r.events.back().kind, "run_started");
}

TEST(Stepper, StartUpFailsWhenNobodyComesOrEveryAgentExited) {
  Rig timeout;
  const auto st = timeout.core.startup(10.5, std::vector<char>(3, 0), Peers{true, 1});
  EXPECT_EQ(st.state, Stepper::Startup::kFailed);
  EXPECT_EQ(st.message, "start-up timed out after 10 s: 0 of 3 agents joined, monitor present, launchers 1; lagging: 3 agents not ready");
  // Every agent ready but nobody to record the run: the monitor lagged.
  Rig no_monitor;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(no_monitor.core.on_hello(0, hello(i, 100 + i, i)), Verdict::kJoined);
  const auto alone = no_monitor.core.startup(10.5, no_monitor.reads(), Peers{false, 1});
  EXPECT_EQ(alone.state, Stepper::Startup::kFailed);
  EXPECT_EQ(alone.message, "start-up timed out after 10 s: 3 of 3 agents joined, monitor absent, launchers 1; lagging: the monitor");
  Rig exited;
  for (int i = 0; i < 3; ++i) exited.core.on_exit(ProcessExit{i, 100 + i, 9});
  EXPECT_EQ(exited.core.startup(0.1, exited.reads(), Peers{true, 1}).state, Stepper::Startup::kFailed);
  Rig stopping;
  EXPECT_EQ(stopping.core.startup(10.5, std::vector<char>(3, 0), Peers{true, 1}, true).state,
            Stepper::Startup::kWaiting);  // a stop: no timeout decisions
  EXPECT_EQ(stopping.count("robot_lost"), 0);
}

TEST(Stepper, ALeaseLostBeforeTheStartOnlyMeansNotReadyYet) {
  Rig r;
  r.core.on_hello(0, hello(1, 101, 1));
  r.core.on_hello_gone(1, false, 0.5);
  EXPECT_FALSE(r.core.live(1));
  EXPECT_TRUE(r.world.alive(1));
  EXPECT_EQ(r.core.on_hello(0, hello(1, 101, 1)), Verdict::kBack);
  EXPECT_TRUE(r.core.live(1));
}

// ---------------------------------------------------------------- membership

TEST(Stepper, ForeignIdHellosAreRejectedAndCounted) {
  Rig r(4, scenario::Mode::kLockstep, 2);  // shards {0, 1}, {2, 3}
  EXPECT_EQ(r.core.on_hello(0, hello(7, 1, 7)), Verdict::kRejected);  // not in the run
  EXPECT_EQ(r.core.on_hello(0, hello(2, 1, 2)), Verdict::kRejected);  // another shard's robot
  Hello wrong = hello(1, 1, 1);
  wrong.partition = "r0";
  EXPECT_EQ(r.core.on_hello(0, wrong), Verdict::kRejected);  // not its own partition
  EXPECT_EQ(r.core.on_hello(0, hello(0, 100, 0)), Verdict::kJoined);
  EXPECT_EQ(r.core.on_hello(0, hello(0, 100, 0)), Verdict::kRepeat);
  EXPECT_EQ(r.core.on_hello(0, hello(0, 666, 9)), Verdict::kClaimed);  // a second process
  r.core.on_hello_gone(0, true, 0.0);  // disposed by another process
  EXPECT_TRUE(r.core.live(0));
  EXPECT_EQ(r.core.rejected().at("swarm_hello"), 5u);
  EXPECT_EQ(r.count("message_rejected"), 5);
  EXPECT_EQ(r.core.pid(0), 100);
  EXPECT_EQ(r.core.present(), 1);
}

TEST(Stepper, AHelloTheLauncherDidNotVouchForTakesNoRobot) {
  // A rogue's durable hello, there before the robot's own: refused, and the robot's own then joins.
  Rig r;
  Hello rogue = hello(0, 1, 9, "rogue");
  rogue.vouched = false;
  EXPECT_EQ(r.core.on_hello(0, rogue), Verdict::kRejected);
  EXPECT_EQ(r.core.present(), 0);
  EXPECT_EQ(r.core.on_hello(0, hello(0, 100, 0)), Verdict::kJoined);
  EXPECT_EQ(r.core.on_hello(0, rogue), Verdict::kRejected) << "not a second claimant either";
  EXPECT_EQ(r.core.pid(0), 100);
  EXPECT_EQ(r.core.rejected().at("swarm_hello"), 2u);
  EXPECT_EQ(r.count("message_rejected"), 2);
}

TEST(Stepper, RejectionsPastTheTwentiethAreCountedNotRecorded) {
  Rig r;
  for (int k = 0; k < 30; ++k) r.core.on_hello(0, hello(50 + k, 1, 1));
  EXPECT_EQ(r.core.rejected().at("swarm_hello"), 30u);
  EXPECT_EQ(r.count("message_rejected"), 20);
}

TEST(Stepper, CommandsFromAnotherProcessOrMalformedAreRejected) {
  Rig r;
  r.start();
  r.core.wake_due(2.0);
  r.answer(1, 2);  // robot 2's process answers for robot 1
  EXPECT_TRUE(r.core.waiting(1));
  Command bad = drive(0, 0, 1e9, 0.0, 1);
  r.core.on_command(0, bad, [] { return who(0); });
  EXPECT_TRUE(r.core.waiting(0));
  EXPECT_EQ(r.core.rejected().at("swarm_command"), 2u);
  r.answer(0);
  r.answer(0);  // a duplicate: harmless, dropped
  EXPECT_EQ(r.core.dropped(), 1u);
  EXPECT_FALSE(r.core.waiting(0));
}

// -------------------------------------------------------------- lease lapses

TEST(Stepper, ALapsedLeaseOfALiveLocalProcessIsWaitedForThenLostWhenItDies) {
  Rig r;
  r.start();
  r.core.wake_due(2.0);
  r.answer(0);
  r.answer(2);
  r.core.on_hello_gone(1, false, 2.5);  // its process (PID 101) still runs
  EXPECT_TRUE(r.core.lapsed(1));
  EXPECT_TRUE(r.world.alive(1));
  EXPECT_EQ(r.count("lease_lapsed", 1), 1);
  r.core.check_lapsed(3.0);
  EXPECT_FALSE(r.core.barrier_done());  // waited for
  r.running.erase(101);
  r.core.check_lapsed(3.5);
  EXPECT_FALSE(r.world.alive(1));
  EXPECT_EQ(r.count("robot_lost", 1), 1);
  EXPECT_TRUE(r.core.barrier_done());
  EXPECT_FALSE(r.core.seed_determined());
}

TEST(Stepper, ALapsedProcessThatIsHeardAgainGetsItsFrameAgain) {
  Rig r;
  r.start();
  r.core.wake_due(2.0);
  r.core.on_hello_gone(1, false, 2.5);
  const Frame* resend = nullptr;
  EXPECT_EQ(r.core.on_hello(0, hello(1, 101, 1), &resend), Verdict::kBack);
  ASSERT_NE(resend, nullptr);
  EXPECT_EQ(resend->robot, 1);
  EXPECT_EQ(resend->step, 0);
  EXPECT_FALSE(r.core.lapsed(1));
  EXPECT_EQ(r.count("robot_lost"), 0);
  EXPECT_TRUE(r.core.seed_determined());
}

TEST(Stepper, ALostLeaseOfAProcessOnAnotherHostIsARobotLost) {
  Rig r;
  r.core.on_hello(0, hello(0, 100, 0));
  r.core.on_hello(0, hello(1, 101, 1, "elsewhere"));
  r.core.on_hello(0, hello(2, 102, 2));
  r.running = {100, 101, 102};  // a PID of this host that is not robot 1's process
  ASSERT_EQ(r.core.startup(1.0, r.reads(), Peers{true, 1}).state, Stepper::Startup::kStarted);
  r.core.on_hello_gone(1, false, 2.0);
  EXPECT_FALSE(r.world.alive(1));
  EXPECT_EQ(r.count("robot_lost", 1), 1);
  EXPECT_EQ(r.events.back().detail, "agent process lost");
}

// ------------------------------------------------------------ the barrier

TEST(Stepper, TheBarrierWaitsForEveryDueRobotAndNotForADeadOne) {
  Rig r;
  r.start();
  EXPECT_EQ(r.core.wake_due(2.0), (std::vector<int>{0, 1, 2}));
  r.answer(2);
  r.answer(0);
  EXPECT_FALSE(r.core.barrier_done());
  r.running.erase(101);
  r.core.on_hello_gone(1, false, 2.1);  // died in the barrier
  EXPECT_FALSE(r.world.alive(1));
  EXPECT_TRUE(r.core.barrier_done());
  r.core.finish_barrier();
  r.core.advance();
  EXPECT_EQ(r.core.wake_due(3.0), (std::vector<int>{0, 2}));
}

TEST(Stepper, AnAnswerForAnotherStepIsDroppedAndTheBarrierHolds) {
  Rig r;
  r.start();
  r.core.wake_due(2.0);
  r.core.on_command(0, drive(1, 5, 0.0, 0.0, 6), [] { return who(1); });
  EXPECT_EQ(r.core.dropped(), 1u);
  EXPECT_TRUE(r.core.waiting(1));
  EXPECT_EQ(r.count("message_dropped"), 1);
}

TEST(Stepper, NoAnswerWithinTheAnswerTimeoutIsAHungRobot) {
  Rig r;
  r.start();
  r.core.wake_due(10.0);
  r.answer(0);
  r.answer(2);
  EXPECT_TRUE(r.core.check_hung(14.9).empty());
  EXPECT_TRUE(r.world.alive(1));
  EXPECT_EQ(r.core.check_hung(15.1), (std::vector<ProcessOrder>{{1, Action::kKill}}));
  EXPECT_FALSE(r.world.alive(1));
  EXPECT_EQ(r.count("robot_hung", 1), 1);
  EXPECT_EQ(r.events.back().detail, "hung");  // the robot_lost that follows
  EXPECT_EQ(r.count("robot_lost", 1), 1);
  EXPECT_TRUE(r.core.barrier_done());
  EXPECT_FALSE(r.core.seed_determined());
}

// ------------------------------------------------------------ freeze, thaw

TEST(Stepper, AFrozenRobotIsExcusedAndAThawedOneForThirtySeconds) {
  Rig r;
  r.world.schedule(process_fault(FaultKind::kFreeze, 1, 1, 2));  // steps 1 and 2
  r.start();
  r.lockstep_step(1.0);
  EXPECT_EQ(r.core.begin_step(2.0), (std::vector<ProcessOrder>{{1, Action::kStop}}));
  EXPECT_EQ(r.core.wake_due(2.0), (std::vector<int>{0, 2}));  // frozen: not due
  r.answer(0);
  r.answer(2);
  r.running.erase(101);  // as if its host were gone: a frozen robot is still excused
  r.core.on_hello_gone(1, false, 2.0);
  EXPECT_TRUE(r.core.lapsed(1));
  EXPECT_TRUE(r.core.check_hung(100.0).empty());
  r.core.finish_barrier();
  r.core.advance();
  r.lockstep_step(3.0);
  EXPECT_EQ(r.core.begin_step(4.0), (std::vector<ProcessOrder>{{1, Action::kCont}}));
  EXPECT_EQ(r.core.wake_due(4.0), (std::vector<int>{0, 1, 2}));
  r.answer(0);
  r.answer(2);
  r.core.check_lapsed(33.9);
  EXPECT_TRUE(r.world.alive(1));  // thawed 29.9 s ago
  EXPECT_TRUE(r.core.check_hung(33.9).empty());
  r.core.check_lapsed(34.1);
  EXPECT_FALSE(r.world.alive(1));
  EXPECT_EQ(r.count("robot_frozen", 1), 1);
  EXPECT_EQ(r.count("robot_lost", 1), 1);
}

// --------------------------------------------------------------- restarts

/// Runs to the step where robot 1's restart is asked (step 2); returns the orders.
std::vector<ProcessOrder> to_restart(Rig& r) {
  r.world.schedule(process_fault(FaultKind::kRestart, 2, 1));
  r.start();
  r.lockstep_step(1.0);
  r.lockstep_step(1.0);
  return r.core.begin_step(5.0);
}

TEST(Stepper, ARestartIsWaitedForUntilTheFreshProcessIsReached) {
  Rig r;
  EXPECT_EQ(to_restart(r), (std::vector<ProcessOrder>{{1, Action::kRestart}}));
  EXPECT_TRUE(r.core.restarts_pending());
  EXPECT_FALSE(r.world.alive(1));
  r.core.on_hello_gone(1, false, 5.1);  // the old process goes
  r.core.on_exit(ProcessExit{1, 101, 137});  // ... and its exit is no failed restart
  EXPECT_TRUE(r.core.restarts_pending());
  EXPECT_TRUE(r.core.rejoin_candidates().empty());
  EXPECT_EQ(r.core.on_hello(0, hello(1, 201, 11)), Verdict::kRejoined);
  EXPECT_EQ(r.core.pid(1), 201);
  EXPECT_EQ(r.core.rejoin_candidates(), (std::vector<int>{1}));
  r.core.check_restarts(6.0);
  EXPECT_TRUE(r.core.restarts_pending());  // not reached yet
  r.core.on_reached(1);
  EXPECT_FALSE(r.core.restarts_pending());
  EXPECT_TRUE(r.world.alive(1));
  EXPECT_EQ(r.count("robot_back", 1), 1);
  EXPECT_EQ(r.events.back().detail, "restarted");
  EXPECT_EQ(r.core.wake_due(6.0), (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(r.core.seed_determined());
}

TEST(Stepper, ARestartWhoseFreshProcessDiesIsGivenUpAtOnce) {
  Rig r;
  to_restart(r);
  r.core.on_exit(ProcessExit{1, 202, 3});  // a PID that is not the old one: the fresh process
  EXPECT_FALSE(r.core.restarts_pending());
  EXPECT_EQ(r.count("restart_failed", 1), 1);
  EXPECT_EQ(r.events.back().detail, "the fresh process (pid 202) exited with code 3 before it was back");
  EXPECT_FALSE(r.core.seed_determined());
}

TEST(Stepper, ARestartWithoutAFreshProcessIsGivenUpAfterTheRestartTimeout) {
  Rig r;
  to_restart(r);  // asked at 5 s
  r.core.check_restarts(64.9);
  EXPECT_TRUE(r.core.restarts_pending());
  r.core.check_restarts(65.1);
  EXPECT_FALSE(r.core.restarts_pending());
  EXPECT_EQ(r.count("restart_failed", 1), 1);
  EXPECT_EQ(r.events.back().detail, "no fresh process within 60 s");
}

// ------------------------------------------------------------------ realtime

TEST(Stepper, RealtimeASilentLocalProcessIsLostUntilItIsHeardAgain) {
  Rig r(3, scenario::Mode::kRealtime);
  r.start();
  r.core.on_hello_gone(1, false, 2.0);  // PID 101 still runs, but it is silent
  EXPECT_FALSE(r.world.alive(1));
  EXPECT_EQ(r.count("robot_lost", 1), 1);
  EXPECT_EQ(r.events.back().detail, "silent for longer than its lease (its process still runs)");
  EXPECT_FALSE(r.core.lapsed(1));
  EXPECT_EQ(r.core.on_hello(0, hello(1, 101, 1)), Verdict::kBack);
  EXPECT_TRUE(r.world.alive(1));
  EXPECT_EQ(r.count("robot_back", 1), 1);
  EXPECT_FALSE(r.core.seed_determined());
}

TEST(Stepper, RealtimeAFrozenRobotIsNotTakenForLost) {
  Rig r(3, scenario::Mode::kRealtime);
  r.world.schedule(process_fault(FaultKind::kFreeze, 0, 2));
  r.start();
  EXPECT_EQ(r.core.begin_step(1.0), (std::vector<ProcessOrder>{{2, Action::kStop}}));
  r.core.on_hello_gone(2, false, 1.5);
  EXPECT_TRUE(r.world.alive(2));
  EXPECT_TRUE(r.core.lapsed(2));
}

TEST(Stepper, RealtimeTicksAndHeartbeats) {
  Rig r(2, scenario::Mode::kRealtime);
  r.start(4.0);
  EXPECT_EQ(r.core.heartbeat(), 5 * r.s.cadence);  // deliveries deferred
  EXPECT_DOUBLE_EQ(r.core.next_tick_s(), 4.0);
  EXPECT_TRUE(r.core.poll_turn());
  r.core.begin_step(4.0);
  EXPECT_EQ(r.core.tick_frames().size(), 2u);  // first frames
  std::int64_t framed_at = -1;
  for (int k = 1; k <= 5 * r.s.cadence; ++k) {
    r.core.advance();
    EXPECT_EQ(r.core.poll_turn(), k % 10 == 0) << k;
    r.core.begin_step(4.0);
    const auto fs = r.core.tick_frames();
    if (!fs.empty() && framed_at < 0) framed_at = r.world.step();
  }
  EXPECT_EQ(framed_at, 5 * r.s.cadence);  // the next frame is the heartbeat's
  EXPECT_NEAR(r.core.next_tick_s(), 4.0 + 5 * r.s.cadence * r.s.step_ms / 1000.0, 1e-9);
}

TEST(Stepper, RealtimeABroadcastIsHandedOverWhenTheReceiverDecides) {
  Rig r(2, scenario::Mode::kRealtime);
  r.start();
  r.core.begin_step(1.0);
  EXPECT_EQ(r.core.tick_frames().size(), 2u);
  r.core.on_command(0, drive(1, r.world.step(), 0.0, 0.0, 1000), [] { return who(1); });  // decides at 1000
  Command c = drive(0, r.world.step(), 0.0, 0.0, 1000);
  c.broadcast = Payload{0, 1, 0, {}, {}, 0};
  r.core.on_command(0, c, [] { return who(0); });
  EXPECT_TRUE(r.core.delivery_frames().empty());  // deferred: robot 1 reads it when it decides
  r.core.on_command(0, drive(1, r.world.step(), 0.0, 0.0, r.world.step() + 1), [] { return who(1); });  // decides now
  r.core.on_command(0, c, [] { return who(0); });
  const auto fs = r.core.delivery_frames();
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(fs[0].robot, 1);
  EXPECT_EQ(fs[0].deliveries.size(), 2u);
  EXPECT_TRUE(r.core.delivery_frames().empty());  // handed over once
}

TEST(Stepper, LockstepPollsEveryHundredSteps) {
  Rig r;
  r.start();
  int turns = 0;
  for (int k = 0; k < 250; ++k) {
    turns += r.core.poll_turn() ? 1 : 0;
    r.lockstep_step(2.0);
  }
  EXPECT_EQ(turns, 3);  // steps 0, 100, 200
}

// ------------------------------------------------- the one entry point, on()

using Next = Actions::Next;

/// The edge's lockstep loop in miniature: Tick, carry out, do what `next` asks.
/// Every woken robot but `silent` answers at once; what the edge would read
/// (hellos, exits, reached) comes from `on_next`, the hand-made wire.
struct Edge {
  explicit Edge(Rig& rig) : r(rig) {}
  Rig& r;
  std::set<int> silent;
  std::map<int, int> writer;           ///< robot -> its process's participant (who()), when not its own id
  std::vector<Next> trail;            ///< every Tick's next
  std::vector<ProcessOrder> orders;   ///< every order published
  std::vector<std::int64_t> snapshots;  ///< the steps whose snapshot went out
  std::function<void(const Actions&)> on_next = [](const Actions&) {};

  /// Ticks at `now_s` until the step is done (true), the run is over, or a
  /// second kAnswers in a row says that a robot is still waited for (false).
  bool step(double now_s) {
    bool waited = false;
    for (int k = 0; k < 100; ++k) {
      const Actions a = r.core.on(input::Tick{}, now_s);
      trail.push_back(a.next);
      orders.insert(orders.end(), a.orders.begin(), a.orders.end());
      if (a.snapshot) snapshots.push_back(r.world.step());
      for (int i : a.woken) {
        if (!silent.count(i)) r.core.on(input::CommandRead{0, drive(i, r.world.step(), 0.0, 0.0, r.world.step() + 1), [&, i] { return who(writer.count(i) ? writer[i] : i); }}, now_s);
      }
      on_next(a);
      if (a.next == Next::kStepped) return true;
      if (a.next == Next::kOver || (a.next == Next::kAnswers && waited)) return false;
      waited = a.next == Next::kAnswers;
    }
    ADD_FAILURE() << "the sequence never ended";
    return false;
  }
};

TEST(StepperOn, AWholeLockstepRunGoesThroughOnAlone) {
  Rig r;
  r.s.steps = 5;
  r.s.check_interval = 2;
  r.s.sample_interval = 2;
  r.start();
  Edge e{r};
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(e.step(1.0 + k));
  EXPECT_FALSE(e.step(7.0));
  // Step 0 is a poll turn; every step wakes all three, whose answers release it at the next Tick.
  std::vector<Next> expected = {Next::kPoll};
  for (int k = 0; k < 5; ++k) {
    expected.push_back(Next::kAnswers);
    expected.push_back(Next::kStepped);
  }
  expected.push_back(Next::kOver);
  EXPECT_EQ(e.trail, expected);
  EXPECT_EQ(e.snapshots, (std::vector<std::int64_t>{0, 2, 4}));
  EXPECT_EQ(r.world.step(), 5);
  EXPECT_TRUE(e.orders.empty());
  r.core.end(false);
  EXPECT_EQ(r.count("run_completed"), 1);
  EXPECT_EQ(r.count("robot_lost"), 0);
  EXPECT_TRUE(r.core.seed_determined());
}

TEST(StepperOn, AHungRobotIsKilledByOrderAndTheRunGoesOn) {
  Rig r;
  r.s.steps = 4;
  r.start();
  Edge e{r};
  ASSERT_TRUE(e.step(1.0));
  e.silent = {1};
  EXPECT_FALSE(e.step(10.0));           // robot 1 is waited for
  EXPECT_EQ(e.trail.back(), Next::kAnswers);
  EXPECT_FALSE(e.step(14.9));           // ... within answer_timeout (5 s)
  EXPECT_TRUE(r.world.alive(1));
  EXPECT_TRUE(e.step(15.1));            // hung: killed, the step done without it
  EXPECT_EQ(e.orders, (std::vector<ProcessOrder>{{1, Action::kKill}}));
  EXPECT_FALSE(r.world.alive(1));
  EXPECT_EQ(r.count("robot_hung", 1), 1);
  e.silent.clear();
  EXPECT_TRUE(e.step(16.0));            // robot 1 is no longer due
  EXPECT_EQ(r.world.step(), 2);
  EXPECT_FALSE(r.core.seed_determined());
}

TEST(StepperOn, ARestartIsWaitedForThroughRejoinReachAndWait) {
  Rig r;
  r.s.steps = 5;
  r.world.schedule(process_fault(FaultKind::kRestart, 2, 1));
  r.start();
  Edge e{r};
  ASSERT_TRUE(e.step(1.0));
  ASSERT_TRUE(e.step(1.0));
  // Step 2: the restart is ordered; the edge, asked to read, finds first the old
  // process gone, then the fresh one's hello, then that its frames reach it.
  int reads = 0;
  e.on_next = [&](const Actions& a) {
    if (a.next == Next::kRejoin && reads++ == 0) {
      r.core.on(input::HelloGone{1, false}, 5.1);
      r.core.on(ProcessExit{1, 101, 137}, 5.1);
    } else if (a.next == Next::kRejoin) {
      r.core.on(input::HelloRead{0, hello(1, 201, 11)}, 5.2);
    } else if (a.next == Next::kReach) {
      EXPECT_EQ(a.reach, (std::vector<int>{1}));
      r.core.on(input::Reached{1}, 5.3);
      e.writer[1] = 11;  // the fresh process answers from now on
    }
  };
  const std::size_t before = e.trail.size();
  EXPECT_TRUE(e.step(5.0));  // then robots 0, 1 and 2 are woken, answer and release the step
  EXPECT_EQ(e.orders, (std::vector<ProcessOrder>{{1, Action::kRestart}}));
  const std::vector<Next> seen(e.trail.begin() + static_cast<std::ptrdiff_t>(before), e.trail.end());
  EXPECT_EQ(seen, (std::vector<Next>{Next::kRejoin, Next::kWait, Next::kRejoin, Next::kReach, Next::kAnswers,
                                     Next::kStepped}));
  EXPECT_TRUE(r.world.alive(1));
  EXPECT_EQ(r.core.pid(1), 201);
  EXPECT_EQ(r.world.step(), 2);
  EXPECT_EQ(r.count("robot_back", 1), 1);
  EXPECT_TRUE(r.core.seed_determined());
}

TEST(StepperOn, LiveFaultsAndForeignWritersAreTheCoresToRecord) {
  Rig r;
  r.start();
  const Actions a = r.core.on(input::LiveFault{7, "{kind: kill, robot: 1}", true, ""}, 1.0);
  ASSERT_EQ(a.replies.size(), 1u);
  EXPECT_EQ(a.replies[0].seq, 7);
  EXPECT_TRUE(a.replies[0].reply.accepted) << a.replies[0].reply.message;
  EXPECT_EQ(r.count("fault_received"), 1);
  EXPECT_TRUE(r.core.on(input::LiveFault{8, "{kind: kill}", false, "0a0b"}, 1.0).replies.empty());
  EXPECT_EQ(r.count("message_rejected"), 1);
  r.core.on(input::ForeignWriter{"swarm_frame: a stranger"}, 1.0);
  EXPECT_EQ(r.count("foreign_writer"), 1);
  EXPECT_EQ(r.core.take_events().size(), 0u);  // count() drained them already
}

TEST(StepperOn, AStopInTheBarrierAppliesTheAnswersSoFar) {
  Rig r;
  r.s.steps = 3;
  r.start();
  Edge e{r};
  e.silent = {2};
  EXPECT_FALSE(e.step(1.0));
  r.core.end(true);
  EXPECT_EQ(r.world.step(), 0);
  EXPECT_EQ(r.count("run_interrupted"), 1);
}

}  // namespace
}  // namespace swarm::world
