// swarm run's supervision rules (deploy/launcher/supervisor.hpp): scripted
// child exits, stop signals and a fake clock; no processes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/exit_codes.hpp"
#include "launcher/supervisor.hpp"

namespace swarm::launcher {
namespace {

using K = Order::Kind;
const Order kStopWorld{K::kAskToStop, Child::kWorld};
const Order kStopMonitor{K::kAskToStop, Child::kMonitor};
const Order kKillWorld{K::kKill, Child::kWorld};
const Order kKillMonitor{K::kKill, Child::kMonitor};
const Order kRestart{K::kRestartMonitor, Child::kMonitor};
const Order kKillAll{K::kKillAll};

using Orders = std::vector<Order>;

Supervisor make() { return Supervisor({}, "RUN/logs/world.log", "RUN/logs/monitor.log"); }

TEST(Supervisor, ACleanRunCompletesWithExitZero) {
  auto sup = make();
  EXPECT_TRUE(sup.tick(0.0, std::nullopt).empty());
  EXPECT_TRUE(sup.on_world_exit(0, 10.0).empty());
  EXPECT_FALSE(sup.done());
  EXPECT_TRUE(sup.wants_record_size());
  EXPECT_TRUE(sup.on_monitor_exit(0, 11.0).empty());
  EXPECT_TRUE(sup.done());
  const auto o = sup.finish(true);
  EXPECT_EQ(o.status, "completed");
  EXPECT_EQ(o.code, exit_code::kOk);
  EXPECT_TRUE(o.message.empty());
}

TEST(Supervisor, ARecordWithoutTheFinalStepFailsTheRun) {
  auto sup = make();
  sup.on_world_exit(0, 1.0);
  sup.on_monitor_exit(0, 2.0);
  const auto o = sup.finish(false);
  EXPECT_EQ(o.status, "failed");
  EXPECT_EQ(o.code, exit_code::kFailed);
  EXPECT_EQ(o.message, "the monitor did not record the final step");
}

TEST(Supervisor, TheWorldDiesTheMonitorIsAskedToStopAndKilledAfterTheGrace) {
  auto sup = make();
  EXPECT_EQ(sup.on_world_exit(1, 5.0), Orders{kStopMonitor});
  EXPECT_EQ(sup.outcome().status, "failed");
  EXPECT_EQ(sup.outcome().message, "world_server exited with code 1 (see RUN/logs/world.log)");
  EXPECT_TRUE(sup.tick(24.0, 100).empty());  // within the 20 s grace
  EXPECT_EQ(sup.tick(25.5, 100), Orders{kKillMonitor});
  sup.on_monitor_exit(137, 26.0);
  EXPECT_TRUE(sup.done());
  // Failed stays failed, whatever the record says.
  EXPECT_EQ(sup.finish(true).code, exit_code::kFailed);
}

TEST(Supervisor, AMonitorThatDiesMidRunIsRestartedThreeTimesThenTheRunFails) {
  auto sup = make();
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(sup.on_monitor_exit(9, 1.0 * i), Orders{kRestart}) << i;
    EXPECT_EQ(sup.monitor_restarts(), i);
    EXPECT_FALSE(sup.done());
  }
  // Restarts given up: the run fails and the world is asked to stop.
  EXPECT_EQ(sup.on_monitor_exit(9, 4.0), Orders{kStopWorld});
  EXPECT_EQ(sup.monitor_restarts(), 3);
  EXPECT_EQ(sup.outcome().message, "monitor exited with code 9 before the run ended (see RUN/logs/monitor.log)");
  EXPECT_TRUE(sup.tick(23.0, std::nullopt).empty());
  sup.on_world_exit(0, 24.0);  // a world asked to stop ends cleanly
  EXPECT_TRUE(sup.done());
  const auto o = sup.finish(false);
  EXPECT_EQ(o.status, "failed");
  EXPECT_EQ(o.message, "monitor exited with code 9 before the run ended (see RUN/logs/monitor.log)");
}

TEST(Supervisor, AMonitorThatCannotBeRestartedFailsTheRun) {
  auto sup = make();
  EXPECT_EQ(sup.on_monitor_exit(9, 1.0), Orders{kRestart});
  EXPECT_EQ(sup.on_monitor_restart_failed("fork: out of memory", 1.0), Orders{kStopWorld});
  EXPECT_EQ(sup.outcome().message, "could not restart the monitor: fork: out of memory");
  sup.on_world_exit(0, 2.0);
  EXPECT_TRUE(sup.done());
  EXPECT_EQ(sup.finish(false).code, exit_code::kFailed);
}

TEST(Supervisor, AMonitorAskedToStopIsNotRestarted) {
  auto sup = make();
  sup.on_stop_signal(1, 1.0);  // asks the world
  sup.on_world_exit(0, 2.0);
  // The monitor was asked by nobody yet; a clean world then a monitor crash after the world: no restart.
  EXPECT_TRUE(sup.on_monitor_exit(9, 3.0).empty());
  EXPECT_TRUE(sup.done());
  EXPECT_EQ(sup.monitor_restarts(), 0);
}

TEST(Supervisor, InterruptedAsksTheWorldThenASecondSignalKillsAll) {
  auto sup = make();
  EXPECT_EQ(sup.on_stop_signal(1, 3.0), Orders{kStopWorld});
  EXPECT_EQ(sup.outcome().status, "interrupted");
  EXPECT_EQ(sup.outcome().code, exit_code::kInterrupted);
  EXPECT_TRUE(sup.on_stop_signal(1, 3.1).empty());  // said once
  EXPECT_EQ(sup.on_stop_signal(2, 4.0), Orders{kKillAll});
  // A world killed while interrupting does not turn the run into a failure.
  sup.on_world_exit(137, 4.1);
  sup.on_monitor_exit(0, 4.2);
  const auto o = sup.finish(false);
  EXPECT_EQ(o.status, "interrupted");
  EXPECT_EQ(o.code, exit_code::kInterrupted);
}

TEST(Supervisor, AWorldThatIgnoresTheStopIsKilledAfterTheGrace) {
  auto sup = make();
  EXPECT_EQ(sup.on_stop_signal(1, 3.0), Orders{kStopWorld});
  EXPECT_TRUE(sup.tick(22.9, std::nullopt).empty());
  EXPECT_EQ(sup.tick(23.5, std::nullopt), Orders{kKillWorld});
  sup.on_world_exit(137, 23.6);
  EXPECT_TRUE(sup.tick(24.0, std::nullopt).empty());  // gone: nothing more to kill
}

TEST(Supervisor, InterruptedAfterTheWorldEndedAsksTheMonitor) {
  auto sup = make();
  sup.on_world_exit(0, 1.0);
  EXPECT_EQ(sup.on_stop_signal(1, 2.0), Orders{kStopMonitor});
}

TEST(Supervisor, TheMonitorIsWaitedForWhileItsRecordGrows) {
  auto sup = make();
  sup.tick(0.0, std::nullopt);
  sup.on_world_exit(0, 10.0);
  // Growing: no order however long after the world ended.
  for (double t = 11.0; t < 100.0; t += 5.0) {
    EXPECT_TRUE(sup.tick(t, static_cast<std::uintmax_t>(t * 100)).empty()) << t;
  }
  // Stuck from t = 96: asked to stop 30 s later, killed 20 s after that.
  EXPECT_TRUE(sup.tick(120.0, 9600).empty());
  EXPECT_EQ(sup.tick(126.5, 9600), Orders{kStopMonitor});
  EXPECT_EQ(sup.tick(140.0, 9600), Orders{kStopMonitor});  // asked again, the grace counts from the first
  EXPECT_EQ(sup.tick(147.0, 9600), (Orders{kStopMonitor, kKillMonitor}));
}

TEST(Supervisor, AgentsThatExitEarlyAreCountedUnlessOrderedOrClean) {
  auto sup = make();
  sup.on_agent_exit(0, false);    // told to stop
  sup.on_agent_exit(137, true);   // killed on the world's process order
  sup.on_agent_exit(1, false);    // a robot failure
  sup.on_agent_exit(139, false);  // crashed
  EXPECT_EQ(sup.agents_exited_early(), 2);
  EXPECT_FALSE(sup.done());  // agents never end the run
}

TEST(Supervisor, ARobotProgramThatRefusesItsInputFailsTheRunWithExitTwo) {
  auto sup = make();
  sup.on_agent_exit(2, false);  // e.g. an unknown option of the user's program
  sup.on_agent_exit(2, false);
  sup.on_agent_exit(2, true);   // killed on an order: not the program's refusal
  EXPECT_TRUE(sup.on_world_exit(3, 1.0) == Orders{kStopMonitor});  // every agent gone before the start
  EXPECT_TRUE(sup.on_monitor_exit(0, 2.0).empty());
  const auto o = sup.finish(false);
  EXPECT_EQ(o.status, "failed");
  EXPECT_EQ(o.code, exit_code::kBadInput);
  EXPECT_EQ(o.message, "the robot program refused its input: 2 agents exited with code 2");
  EXPECT_EQ(sup.agents_refused_input(), 2);
  // Interrupted stays interrupted.
  auto stopped = make();
  stopped.on_agent_exit(2, false);
  stopped.on_stop_signal(1, 0.5);
  stopped.on_world_exit(0, 1.0);
  stopped.on_monitor_exit(0, 1.5);
  EXPECT_EQ(stopped.finish(true).code, exit_code::kInterrupted);
}

TEST(Supervisor, AWorldFailureAfterTheMonitorEndedAsksNothing) {
  auto sup = make();
  EXPECT_TRUE(sup.on_monitor_exit(0, 1.0).empty());  // exit 0: it recorded the final snapshot
  EXPECT_FALSE(sup.done());
  EXPECT_TRUE(sup.on_world_exit(1, 2.0).empty());
  EXPECT_TRUE(sup.done());
  EXPECT_EQ(sup.finish(true).status, "failed");
}

}  // namespace
}  // namespace swarm::launcher
