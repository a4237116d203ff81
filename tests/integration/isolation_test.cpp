// Isolation and supervision over real processes: a run folder is held by its
// launcher; agents that die or hang at start-up, after a restart or in the
// lockstep barrier are given up without waiting out the long timeouts; and
// concurrent runs on one host do not disturb each other.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness.hpp"

namespace swarm::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

nlohmann::json summary_of(const std::string& dir) {
  const std::string text = read_file(dir + "/summary.json");
  return text.empty() ? nlohmann::json::object() : nlohmann::json::parse(text);
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// The world's progress file: the step it is at (-1 before it started).
long long progress_step(const std::string& run) {
  std::ifstream in(run + "/progress");
  long long step = -1;
  in >> step;
  return in ? step : -1;
}

/// PID of robot `id`'s agent of the run in `run` (its command line names the run's scenario).
pid_t agent_pid(const std::string& run, int id) {
  for (pid_t p : processes_with(run + "/scenario.yaml --id " + std::to_string(id) + " ")) {
    if (read_file("/proc/" + std::to_string(p) + "/cmdline").find("robot_agent") != std::string::npos) return p;
  }
  return 0;
}

/// The environment variable the agents read for test faults (robot_agent/dds/agent_main.cpp), set while in scope.
struct TestFault {
  explicit TestFault(const std::string& spec) { setenv("SWARM_TEST_BEFORE_HELLO", spec.c_str(), 1); }
  ~TestFault() { unsetenv("SWARM_TEST_BEFORE_HELLO"); }
};

// ------------------------------------------------------------------ the run folder

TEST(RunFolder, HeldByItsLauncherAndAFinishedRunOverwrittenOnlyWithForce) {
  const auto dir = fresh_dir("iso-folder");
  const std::string run = dir + "/run";
  const pid_t launcher = start_swarm({"run", "--robots", "4", "--steps", "100000000", "--out", run, "--quiet"}, dir);
  ASSERT_TRUE(eventually([&] { return progress_step(run) >= 0; }, 120.0)) << read_file(dir + "/launcher.err");
  const std::string scenario_before = read_file(run + "/scenario.yaml");

  // A second launcher into the running run's folder: refused, one line, nothing started.
  const auto second = run_swarm({"run", "--robots", "3", "--steps", "100", "--out", run, "--quiet"}, 60.0);
  EXPECT_EQ(second.code, 2) << second.err;
  EXPECT_EQ(lines(second.err), 1) << second.err;
  EXPECT_NE(second.err.find("swarm: --out: value '" + run + "': "), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("running run"), std::string::npos) << second.err;
  EXPECT_EQ(read_file(run + "/scenario.yaml"), scenario_before) << "the refused launcher wrote into the folder";
  EXPECT_TRUE(processes_with("--robots 3 --steps 100 --out " + run).empty());
  // --force does not take a running run's folder either.
  const auto forced = run_swarm({"run", "--robots", "3", "--steps", "100", "--out", run, "--force", "--quiet"}, 60.0);
  EXPECT_EQ(forced.code, 2) << forced.err;

  // The lock is close-on-exec: none of the launcher's children holds it.
  for (pid_t p : processes_with(run + "/")) {
    if (p == launcher) continue;
    std::error_code ec;
    for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(p) + "/fd", ec)) {
      std::error_code lec;
      EXPECT_NE(fs::read_symlink(fd.path(), lec).filename().string(), "launcher.lock") << "pid " << p << " holds the lock";
    }
  }

  ASSERT_EQ(kill(launcher, SIGINT), 0);
  ASSERT_EQ(wait_swarm(launcher, 120.0), 130) << read_file(dir + "/launcher.err");
  ASSERT_TRUE(fs::exists(run + "/summary.json"));

  // A finished run: refused without --force, overwritten with it.
  const auto again = run_swarm({"run", "--robots", "3", "--steps", "300", "--out", run, "--quiet"}, 60.0);
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_EQ(lines(again.err), 1) << again.err;
  EXPECT_NE(again.err.find("swarm: --out: value '" + run + "': "), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(summary_of(run).value("status", ""), "interrupted") << "the refused launcher changed the record";
  const auto overwrite = run_swarm({"run", "--robots", "3", "--steps", "300", "--out", run, "--force", "--quiet"}, 120.0);
  ASSERT_EQ(overwrite.code, 0) << overwrite.err;
  EXPECT_EQ(summary_of(run).value("status", ""), "completed");
  EXPECT_EQ(summary_of(run).value("robots", 0), 3);
}

TEST(RunFolder, AKilledLaunchersFolderIsIncompleteAndAnEmptyOutIsRefused) {
  const auto dir = fresh_dir("iso-incomplete");
  const std::string run = dir + "/run";
  const pid_t launcher = start_swarm({"run", "--robots", "3", "--steps", "100000000", "--out", run, "--quiet"}, dir);
  ASSERT_TRUE(eventually([&] { return progress_step(run) >= 0 && fs::exists(run + "/metrics.csv"); }, 120.0))
      << read_file(dir + "/launcher.err");
  ASSERT_EQ(kill(launcher, SIGKILL), 0);
  EXPECT_EQ(wait_swarm(launcher, 30.0), 128 + SIGKILL);
  // Its children go with it (they watch their parent); then the folder is free but not finished.
  EXPECT_TRUE(eventually([&] { return processes_with(run + "/").empty(); }, 60.0));
  for (pid_t p : processes_with(run + "/")) kill(p, SIGKILL);
  EXPECT_FALSE(fs::exists(run + "/summary.json"));
  const auto again = run_swarm({"run", "--robots", "3", "--steps", "300", "--out", run, "--quiet"}, 60.0);
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_EQ(lines(again.err), 1) << again.err;
  EXPECT_NE(again.err.find("incomplete run"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  // A summary.json that is not a launcher's finished one (e.g. cut short by a full disk): incomplete too.
  std::ofstream(run + "/summary.json") << "{\"robots\": 3";
  const auto cut = run_swarm({"run", "--robots", "3", "--steps", "300", "--out", run, "--quiet"}, 60.0);
  EXPECT_EQ(cut.code, 2) << cut.err;
  EXPECT_NE(cut.err.find("incomplete run (summary.json"), std::string::npos) << cut.err;
  const auto forced = run_swarm({"run", "--robots", "3", "--steps", "300", "--out", run, "--force", "--quiet"}, 120.0);
  ASSERT_EQ(forced.code, 0) << forced.err;
  EXPECT_EQ(summary_of(run).value("status", ""), "completed");
  EXPECT_FALSE(fs::exists(run + "/summary.json.tmp"));

  const auto empty = run_swarm({"run", "--robots", "3", "--steps", "300", "--out", "", "--quiet"}, 60.0);
  EXPECT_EQ(empty.code, 2) << empty.err;
  EXPECT_EQ(lines(empty.err), 1) << empty.err;
  EXPECT_NE(empty.err.find("--out: value '': "), std::string::npos) << empty.err;
}

/// A tmpfs of its own for one test (root only), unmounted however the test ends.
struct SmallTmpfs {
  std::string path;
  std::string why_not;  ///< empty when mounted
  SmallTmpfs(const std::string& at, const std::string& size) : path(at) {
    fs::create_directories(path);
    if (geteuid() != 0) {
      why_not = "not root: a tmpfs cannot be mounted";
    } else if (mount("tmpfs", path.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, ("size=" + size + ",mode=0755").c_str()) != 0) {
      why_not = std::string("mount -t tmpfs: ") + std::strerror(errno);
    }
  }
  ~SmallTmpfs() {
    if (why_not.empty()) umount2(path.c_str(), MNT_DETACH);
  }
};

TEST(RunFolder, AFullDiskEndsTheRunWithNoHalfSummaryAndSaysSo) {
  const auto dir = fresh_dir("iso-full-disk");
  SmallTmpfs disk(dir + "/disk", "1m");
  if (!disk.why_not.empty()) GTEST_SKIP() << disk.why_not;
  const std::string run = disk.path + "/run";
  // 20 robots' poses over 100,000 steps are about 1.1 MB in poses.csv alone, as much in run.sqlite.
  const auto r = run_swarm({"run", "--robots", "20", "--steps", "100000", "--out", run}, 240.0);
  EXPECT_NE(r.code, 0) << r.err;
  EXPECT_NE(r.code, 128 + SIGSEGV) << r.err;
  if (fs::exists(run + "/summary.json")) {
    const std::string text = read_file(run + "/summary.json");
    ASSERT_FALSE(text.empty()) << "a 0-byte summary.json";
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(text)) << text;
    EXPECT_TRUE(j.contains("status")) << text;
  }
  EXPECT_FALSE(fs::exists(run + "/summary.json.tmp"));
  if (fs::exists(run + "/progress")) {
    EXPECT_FALSE(read_file(run + "/progress").empty()) << "a 0-byte progress";
  }
  // The cause, in one line that names the file or the folder.
  std::string said;
  std::istringstream lines_of_err(r.err);
  for (std::string line; std::getline(lines_of_err, line);) {
    if (line.find("no space left on device") != std::string::npos && line.find(run) != std::string::npos) said = line;
  }
  EXPECT_FALSE(said.empty()) << "no line says the disk is full:\n" << r.err;
  std::cerr << "said: " << said << "\n";
  EXPECT_TRUE(eventually([&] { return processes_with(run + "/").empty(); }, 30.0)) << "a process of the run was left behind";
}

// ------------------------------------------------------------------ start-up

TEST(Startup, AnAgentDeadBeforeItsHelloIsLostAtStepZeroWithoutWaitingTheTimeout) {
  const auto dir = fresh_dir("iso-dead-at-start");
  const std::string run = dir + "/run";
  const auto t0 = Clock::now();
  Result r;
  {
    TestFault fault("3:exit");
    r = run_swarm({"run", "--robots", "6", "--steps", "3000", "--seed", "2", "--set", "sample_interval=500", "--out",
                   run, "--quiet"},
                  240.0);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(r.code, 0) << r.err << read_file(run + "/logs/world.log");
  const auto es = events_of(run);
  const auto lost = find(es, "robot_lost", 3);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].step, 0);
  EXPECT_NE(lost[0].detail.find("before the run started"), std::string::npos) << lost[0].detail;
  EXPECT_EQ(find(es, "robot_lost").size(), 1u) << "no other robot lost";
  EXPECT_EQ(find(es, "agent_joined", 3).size(), 0u);
  const auto j = summary_of(run);
  EXPECT_EQ(j.value("status", ""), "completed");
  EXPECT_EQ(j.value("alive", 0), 5);
  EXPECT_EQ(j.value("seed_determined", true), false);
  // The default start-up timeout is 60.6 s here; the world must not have waited it out.
  const double startup = j.value("startup_s", 1e9);
  EXPECT_LT(startup, 30.0);
  RecordProperty("startup_s", std::to_string(startup));
  RecordProperty("wall_s", std::to_string(wall));
  std::cerr << "start-up " << startup << " s, whole run " << wall << " s\n";
}

TEST(Startup, AnAgentThatNeverSaysHelloIsLostAtStepZeroAfterTheStartupTimeout) {
  const auto dir = fresh_dir("iso-silent-at-start");
  const std::string run = dir + "/run";
  Result r;
  {
    TestFault fault("1:stop");
    r = run_swarm({"run", "--robots", "4", "--steps", "2000", "--seed", "2", "--set", "sample_interval=500",
                   "--startup-timeout", "15", "--out", run, "--quiet"},
                  240.0);
  }
  ASSERT_EQ(r.code, 0) << r.err << read_file(run + "/logs/world.log");
  const auto es = events_of(run);
  const auto lost = find(es, "robot_lost", 1);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].step, 0);
  EXPECT_NE(lost[0].detail.find("start-up timeout"), std::string::npos) << lost[0].detail;
  const auto j = summary_of(run);
  EXPECT_EQ(j.value("status", ""), "completed");
  EXPECT_EQ(j.value("alive", 0), 3);
  EXPECT_TRUE(processes_with(run + "/scenario.yaml --id 1 ").empty()) << "the stopped agent was left behind";
}

/// A start-up that cannot finish: the world gives up at its timeout, exits 3
/// (no crash), and the summary says how long it waited, how many joined and
/// which role lagged; nothing is left running.
void expect_truthful_failed_startup(const std::string& run, const Result& r, double timeout_s, int joined,
                                    const std::string& lagging) {
  EXPECT_EQ(r.code, 1) << r.err;
  const auto world_log = read_file(run + "/logs/world.log");
  EXPECT_EQ(world_log.find("exited with code 139"), std::string::npos);
  const auto j = summary_of(run);
  EXPECT_EQ(j.value("status", ""), "failed");
  EXPECT_GE(j.value("startup_s", 0.0), timeout_s) << "the start-up was waited for at least its timeout";
  EXPECT_EQ(j.value("agents_joined", -1), joined);
  const std::string message = j.value("message", "");
  EXPECT_NE(message.find("world_server: start-up timed out after " + std::to_string(static_cast<int>(timeout_s)) + " s: " +
                         std::to_string(joined) + " of 4 agents joined"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("; lagging: " + lagging), std::string::npos) << message;
  EXPECT_EQ(message.find("code 139"), std::string::npos) << message;
  EXPECT_NE(r.err.find("lagging: " + lagging), std::string::npos) << "the launcher's last line says what lagged:\n" << r.err;
  char shown[64];
  std::snprintf(shown, sizeof shown, "(start-up %.2f s)", j.value("startup_s", 0.0));
  EXPECT_NE(r.out.find(shown), std::string::npos) << "the printed summary gives the real start-up:\n" << r.out;
  EXPECT_TRUE(eventually([&] { return processes_with(run + "/").empty(); }, 30.0)) << "a process of the run was left behind";
}

TEST(Startup, AStartUpThatCannotFinishFailsWithATruthfulSummaryAgentsLagging) {
  const auto dir = fresh_dir("iso-startup-agents");
  const std::string run = dir + "/run";
  Result r;
  {
    TestFault fault("*:stop");  // every agent stops itself before its hello
    r = run_swarm({"run", "--robots", "4", "--steps", "2000", "--startup-timeout", "5", "--out", run}, 240.0);
  }
  expect_truthful_failed_startup(run, r, 5.0, 0, "4 agents not ready");
}

TEST(Startup, AStartUpThatCannotFinishFailsWithATruthfulSummaryMonitorLagging) {
  const auto dir = fresh_dir("iso-startup-monitor");
  const std::string run = dir + "/run";
  // The monitor stops itself before its participant exists (a loaded machine that never schedules
  // it), whatever the speed of the agents' start-up: freezing it from here raced a fast start-up.
  pid_t launcher = 0;
  {
    TestFault fault("monitor:stop");
    launcher = start_swarm({"run", "--robots", "4", "--steps", "2000", "--startup-timeout", "10", "--out", run}, dir);
  }
  Result r;
  r.code = wait_swarm(launcher, 240.0);
  r.out = read_file(dir + "/launcher.out");
  r.err = read_file(dir + "/launcher.err");
  for (const pid_t monitor : processes_with("/monitor --scenario " + run + "/")) kill(monitor, SIGCONT);
  expect_truthful_failed_startup(run, r, 10.0, 4, "the monitor");
}

// ------------------------------------------------------------------ restarts

TEST(Restart, AFreshProcessDeadBeforeItsHelloIsGivenUpAtOnce) {
  const auto dir = fresh_dir("iso-restart-dies");
  const std::string run = dir + "/run";
  const std::string marker = dir + "/fresh-processes-die";
  pid_t launcher = 0;
  {
    // Robot 2's processes exit before their hello once the marker exists: the first one runs.
    TestFault fault("2:exit:" + marker);
    launcher = start_swarm({"run", "--robots", "6", "--steps", "100000000", "--seed", "3", "--set",
                            "sample_interval=2000", "--out", run, "--quiet"},
                           dir);
  }
  ASSERT_TRUE(eventually([&] { return progress_step(run) > 0; }, 120.0)) << read_file(dir + "/launcher.err");
  std::ofstream(marker) << "die\n";
  const auto asked = Clock::now();
  const auto f = run_swarm({"fault", run, "restart", "robot=2"}, 60.0);
  ASSERT_EQ(f.code, 0) << f.err;
  ASSERT_TRUE(eventually([&] { return !find(events_of(run), "restart_failed", 2).empty(); }, 45.0))
      << read_file(run + "/events.csv");
  const double given_up_after = std::chrono::duration<double>(Clock::now() - asked).count();
  const auto es = events_of(run);
  const auto failed = find(es, "restart_failed", 2);
  EXPECT_NE(failed[0].detail.find("exited with code 1"), std::string::npos) << failed[0].detail;
  ASSERT_EQ(find(es, "restart_requested", 2).size(), 1u);
  EXPECT_EQ(failed[0].step, find(es, "restart_requested", 2)[0].step) << "lockstep held the step until it gave up";
  EXPECT_LT(given_up_after, 30.0) << "the restart timeout is 60 s";
  std::cerr << "restart given up " << given_up_after << " s after swarm fault\n";
  // The run goes on without robot 2.
  const long long at = progress_step(run);
  EXPECT_TRUE(eventually([&] { return progress_step(run) > at + 10000; }, 60.0));
  ASSERT_EQ(kill(launcher, SIGINT), 0);
  EXPECT_EQ(wait_swarm(launcher, 120.0), 130) << read_file(dir + "/launcher.err");
  EXPECT_EQ(summary_of(run).value("seed_determined", true), false);
}

// ------------------------------------------------------------------ lockstep barrier

TEST(Lockstep, AStoppedAgentIsGivenUpAsHungAfterTheAnswerTimeout) {
  const auto dir = fresh_dir("iso-hung");
  const std::string run = dir + "/run";
  const pid_t launcher = start_swarm({"run", "--robots", "6", "--steps", "600000", "--seed", "5", "--set",
                                      "sample_interval=5000", "--set", "check_interval=1000", "--set", "answer_timeout=5",
                                      "--out", run, "--quiet"},
                                     dir);
  ASSERT_TRUE(eventually([&] { return progress_step(run) >= 0; }, 120.0)) << read_file(dir + "/launcher.err");
  const pid_t victim = agent_pid(run, 2);
  ASSERT_GT(victim, 0);
  // Stopped from outside: not a freeze the world ordered, so nothing excuses it.
  ASSERT_EQ(kill(victim, SIGSTOP), 0);
  const auto stopped = Clock::now();
  ASSERT_TRUE(eventually([&] { return !find(events_of(run), "robot_hung", 2).empty(); }, 120.0))
      << read_file(run + "/events.csv");
  std::cerr << "robot_hung in events.csv " << std::chrono::duration<double>(Clock::now() - stopped).count()
            << " s after SIGSTOP\n";
  ASSERT_EQ(wait_swarm(launcher, 280.0), 0) << read_file(dir + "/launcher.err");
  const auto es = events_of(run);
  const auto hung = find(es, "robot_hung", 2);
  ASSERT_EQ(hung.size(), 1u);
  const auto lost = find(es, "robot_lost", 2);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].step, hung[0].step);
  EXPECT_EQ(find(es, "robot_lost").size(), 1u) << "no other robot lost";
  EXPECT_TRUE(eventually([&] { return kill(victim, 0) != 0; }, 30.0)) << "the hung process was not killed";
  const auto j = summary_of(run);
  EXPECT_EQ(j.value("status", ""), "completed");
  EXPECT_EQ(j.value("alive", 0), 5);
  EXPECT_EQ(j.value("seed_determined", true), false);
}

TEST(Lockstep, AnUndisturbedRunIsSeedDetermined) {
  const auto dir = fresh_dir("iso-seed");
  const auto r = run_swarm({"run", "--robots", "4", "--steps", "2000", "--out", dir + "/run", "--quiet"}, 120.0);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(summary_of(dir + "/run").value("seed_determined", false), true);
}

// ------------------------------------------------------------------ concurrent runs

TEST(Concurrency, EightShortRunsAtOnceAllComplete) {
  const auto dir = fresh_dir("iso-eight");
  constexpr int kRuns = 8;
  std::vector<pid_t> launchers;
  for (int k = 0; k < kRuns; ++k) {
    const std::string sub = dir + "/l" + std::to_string(k);
    fs::create_directories(sub);
    launchers.push_back(start_swarm({"run", "--robots", "10", "--steps", "3000", "--seed", std::to_string(k + 1),
                                     "--out", dir + "/r" + std::to_string(k), "--quiet"},
                                    sub));
  }
  const auto t0 = Clock::now();
  int completed = 0;
  std::vector<int> domains;
  for (int k = 0; k < kRuns; ++k) {
    const double left = 330.0 - std::chrono::duration<double>(Clock::now() - t0).count();
    const int code = wait_swarm(launchers[static_cast<std::size_t>(k)], std::max(1.0, left));
    if (code == -1) kill(launchers[static_cast<std::size_t>(k)], SIGKILL);
    const std::string run = dir + "/r" + std::to_string(k);
    const auto j = summary_of(run);
    EXPECT_EQ(code, 0) << "run " << k << ": " << read_file(dir + "/l" + std::to_string(k) + "/launcher.err");
    if (code == 0 && j.value("status", "") == "completed") ++completed;
    domains.push_back(j.value("domain", -1));
  }
  std::cerr << completed << " of " << kRuns << " runs completed in "
            << std::chrono::duration<double>(Clock::now() - t0).count() << " s\n";
  EXPECT_EQ(completed, kRuns);
  std::sort(domains.begin(), domains.end());
  EXPECT_EQ(std::unique(domains.begin(), domains.end()), domains.end()) << "two runs shared a DDS domain";
}

}  // namespace
}  // namespace swarm::test
