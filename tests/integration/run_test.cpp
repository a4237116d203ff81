// Integration tests: the real launcher, real processes, real Cyclone DDS, real Box2D.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <chrono>

#include "harness.hpp"
#include "scenario/scenario.hpp"

namespace swarm::test {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kMetricsColumns = {
    "step", "robots", "alive", "components", "largest", "connected", "coherent", "edge_connectivity",
    "vertex_connectivity", "area", "area_per_robot", "area_upper", "area_packed", "centroid_x",
    "centroid_y", "beacon_distance", "axial_ratio", "forward", "turn", "reverse", "stop"};
const std::vector<std::string> kPoseColumns = {"step", "robot", "x", "y", "theta", "state", "red",
                                               "group", "insider", "outsider", "degree"};

nlohmann::json summary(const std::string& dir) { return nlohmann::json::parse(read_file(dir + "/summary.json")); }

void expect_no_process_left(const std::string& dir) {
  EXPECT_TRUE(eventually([&] { return processes_with(dir).empty(); }, 10.0))
      << processes_with(dir).size() << " processes of " << dir << " still run";
}

/// Every output of a run, with the right columns; returns the agent PIDs. Poses
/// every `pose` steps (pose_interval: check_interval's 100 unless set).
std::set<long> check_outputs(const std::string& dir, int robots, long long steps, long long sample, long long pose = 100) {
  for (const char* f : {"scenario.yaml", "metrics.csv", "poses.csv", "events.csv", "summary.json"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  }
  const auto metrics = read_csv(dir + "/metrics.csv");
  for (const auto& c : kMetricsColumns) EXPECT_GE(metrics.column(c), 0) << "metrics.csv lacks " << c;
  EXPECT_EQ(static_cast<long long>(metrics.rows.size()), steps / sample + 1);
  for (const auto& row : metrics.rows) EXPECT_EQ(row.size(), metrics.header.size());
  const auto poses = read_csv(dir + "/poses.csv");
  for (const auto& c : kPoseColumns) EXPECT_GE(poses.column(c), 0) << "poses.csv lacks " << c;
  EXPECT_EQ(static_cast<long long>(poses.rows.size()), (steps / pose + 1) * robots);
  const auto events = read_csv(dir + "/events.csv");
  EXPECT_EQ(events.header, (std::vector<std::string>{"step", "kind", "robot", "detail"}));
  std::set<long> pids;
  std::set<int> ids;
  for (const auto& e : events.rows) {
    if (e[1] != "agent_joined") continue;
    ids.insert(std::stoi(e[2]));
    pids.insert(std::stol(e[3].substr(e[3].find("pid=") + 4)));
  }
  EXPECT_EQ(static_cast<int>(ids.size()), robots);
  const auto j = summary(dir);
  for (const char* k : {"robots", "steps", "seed", "mode", "successful", "wall_s", "means", "status"}) {
    EXPECT_TRUE(j.contains(k)) << "summary.json lacks " << k;
  }
  EXPECT_EQ(j["robots"], robots);
  EXPECT_EQ(j["status"], "completed");
  // The resolved scenario repeats the run.
  const auto again = scenario::load(dir + "/scenario.yaml", {});
  EXPECT_EQ(again.robots, robots);
  EXPECT_EQ(again.steps, steps);
  return pids;
}

TEST(EndToEnd, LockstepTwentyRobotsAsTwentyProcesses) {
  const auto dir = fresh_dir("lockstep20");
  const auto r = run_swarm({"run", "--robots", "20", "--steps", "3000", "--seed", "3", "--out", dir});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto pids = check_outputs(dir, 20, 3000, 1000);
  EXPECT_EQ(pids.size(), 20u) << "20 distinct agent PIDs";
  EXPECT_FALSE(pids.count(static_cast<long>(getpid())));
  EXPECT_NE(r.out.find("coherent"), std::string::npos) << "the launcher prints a summary";
  // stderr is not a terminal: plain progress lines (no carriage return), the last with the run's rate.
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  const auto last = r.err.find("[swarm] step 3000/3000 (100%)  alive 20/20  ");
  ASSERT_NE(last, std::string::npos) << r.err;
  const std::string line = r.err.substr(last, r.err.find('\n', last) - last);
  EXPECT_NE(line.find(" steps/s"), std::string::npos) << line;
  EXPECT_EQ(line.find("? steps/s"), std::string::npos) << line;
  expect_no_process_left(dir);
}

TEST(EndToEnd, QuietPrintsNothingOnSuccess) {
  const auto dir = fresh_dir("quiet");
  const auto r = run_swarm({"run", "--robots", "3", "--steps", "300", "--out", dir, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(summary(dir)["status"], "completed");
}

TEST(EndToEnd, RealtimeTwentyRobotsAsTwentyProcesses) {
  const auto dir = fresh_dir("realtime20");
  const auto r = run_swarm({"run", "--robots", "20", "--steps", "600", "--mode", "realtime", "--set", "time_scale=2",
                            "--set", "sample_interval=200", "--out", dir, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto pids = check_outputs(dir, 20, 600, 200);
  EXPECT_EQ(pids.size(), 20u);
  const auto j = summary(dir);
  EXPECT_EQ(j["mode"], "realtime");
  // 600 steps at 5 ms: about 3 s of world time.
  EXPECT_GT(j["world_wall_s"].get<double>(), 2.5);
  expect_no_process_left(dir);
}

TEST(Radio, RobotsBeyondRangeNeverCountEachOther) {
  const auto dir = fresh_dir("beyond-range");
  // Robots 0 and 1 start 20 apart, robot 2 is 200 away from both (R = 40).
  const auto r = run_swarm({"run", "--robots", "3", "--steps", "600", "--set", "initial_poses=[[0,0,180],[20,0,0],[200,0,90]]",
                            "--set", "noise.level=0", "--set", "sample_interval=100", "--out", dir, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto poses = read_csv(dir + "/poses.csv");
  const int robot = poses.column("robot"), degree = poses.column("degree");
  int heard01 = 0;
  for (const auto& row : poses.rows) {
    if (row[static_cast<std::size_t>(robot)] == "2") {
      EXPECT_EQ(row[static_cast<std::size_t>(degree)], "0");
    }
    if (row[static_cast<std::size_t>(robot)] != "2" && row[static_cast<std::size_t>(degree)] == "1") ++heard01;
  }
  EXPECT_GT(heard01, 0) << "robots in range do hear each other";
  const auto metrics = read_csv(dir + "/metrics.csv");
  for (const auto& row : metrics.rows) EXPECT_EQ(row[static_cast<std::size_t>(metrics.column("components"))], "2");
}

TEST(Launcher, SigintStopsEveryProcessAndTheRunFolderSaysSo) {
  const auto dir = fresh_dir("sigint");
  const pid_t pid = start_swarm({"run", "--robots", "10", "--steps", "100000000", "--out", dir + "/run"}, dir);
  ASSERT_TRUE(eventually([&] { return fs::exists(dir + "/run/progress"); }, 60.0));
  kill(pid, SIGINT);
  EXPECT_EQ(wait_swarm(pid, 60.0), 130);
  expect_no_process_left(dir + "/run");
  const auto j = summary(dir + "/run");
  EXPECT_EQ(j["status"], "interrupted");
  EXPECT_NE(read_file(dir + "/run/events.csv").find("run_interrupted"), std::string::npos);
}

TEST(Launcher, ATwiceSigtermedRunsSummaryTellsTheStepsReachedAndTheStartUp) {
  const auto dir = fresh_dir("sigterm");
  const pid_t pid =
      start_swarm({"run", "--robots", "4", "--steps", "100000000", "--set", "sample_interval=1", "--out", dir + "/run"}, dir);
  // Stopped once a few samples are on record.
  long long seen = 0;
  ASSERT_TRUE(eventually(
      [&] {
        std::ifstream in(dir + "/run/progress");
        return static_cast<bool>(in >> seen) && seen >= 1000;
      },
      120.0));
  // Twice, as an impatient user or a service manager does: the second kills every child at once,
  // so the monitor (behind the world with a row per step) may not write its summary; the
  // launcher's must still say how far the run got. The pause only keeps the two signals apart
  // (two pending ones are one); either way the summary must tell the truth.
  kill(pid, SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_swarm(pid, 60.0), 130);
  expect_no_process_left(dir + "/run");
  const auto j = summary(dir + "/run");
  EXPECT_EQ(j["status"], "interrupted");
  ASSERT_TRUE(j.contains("steps_done")) << j.dump();
  EXPECT_GT(j["steps_done"].get<long long>(), 0) << j.dump();
  ASSERT_TRUE(j.contains("steps_reached")) << j.dump();
  EXPECT_GE(j["steps_reached"].get<long long>(), seen);
  EXPECT_GT(j["startup_s"].get<double>(), 0.0) << j.dump();
  const std::string out = read_file(dir + "/launcher.out");
  EXPECT_NE(out.find(" of 100000000 steps"), std::string::npos) << out;
  EXPECT_EQ(out.find("? of"), std::string::npos) << out;
  EXPECT_EQ(out.find("start-up 0.00 s"), std::string::npos) << out;
}

TEST(Launcher, SigkillOfTheLauncherLeavesNoOrphan) {
  const auto dir = fresh_dir("sigkill");
  const pid_t pid = start_swarm({"run", "--robots", "10", "--steps", "100000000", "--out", dir + "/run"}, dir);
  ASSERT_TRUE(eventually([&] { return fs::exists(dir + "/run/progress"); }, 60.0));
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_swarm(pid, 10.0), 128 + SIGKILL);
  expect_no_process_left(dir + "/run");
}

TEST(Faults, AKilledAgentIsARobotFailureNotARunFailure) {
  const auto dir = fresh_dir("agent-killed");
  const pid_t pid = start_swarm({"run", "--robots", "8", "--steps", "300000", "--set", "sample_interval=10000",
                                 "--out", dir + "/run", "--quiet"}, dir);
  // Find robot 3's process from the world's record of who joined.
  long victim = 0;
  ASSERT_TRUE(eventually([&] {
    const auto ev = read_csv(dir + "/run/events.csv");
    for (const auto& e : ev.rows) {
      if (e.size() == 4 && e[1] == "agent_joined" && e[2] == "3") victim = std::stol(e[3].substr(e[3].find("pid=") + 4));
    }
    return victim > 0;
  }, 60.0));
  ASSERT_EQ(kill(static_cast<pid_t>(victim), SIGKILL), 0);
  ASSERT_EQ(wait_swarm(pid, 240.0), 0) << read_file(dir + "/launcher.err");
  const auto events = read_csv(dir + "/run/events.csv");
  bool lost = false;
  for (const auto& e : events.rows) lost = lost || (e[1] == "robot_lost" && e[2] == "3");
  EXPECT_TRUE(lost) << "events.csv records robot 3's loss";
  const auto metrics = read_csv(dir + "/run/metrics.csv");
  EXPECT_EQ(metrics.rows.back()[static_cast<std::size_t>(metrics.column("alive"))], "7");
  EXPECT_EQ(summary(dir + "/run")["agents_exited_early"], 1);
  expect_no_process_left(dir + "/run");
}

TEST(Faults, MalformedAndForeignMessagesAreRejectedAndCounted) {
  const auto dir = fresh_dir("rogue");
  // The world's own checks, without DDS Security (which keeps this rogue out
  // altogether: security_integration_test).
  const pid_t pid = start_swarm({"run", "--robots", "4", "--steps", "1000", "--mode", "realtime", "--set",
                                 "time_scale=1", "--out", dir + "/run", "--quiet", "--security", "off"}, dir);
  ASSERT_TRUE(eventually([&] { return fs::exists(dir + "/run/progress"); }, 60.0));
  const std::string domain = read_file(dir + "/run/dds/domain");
  const std::string cmd = "CYCLONEDDS_URI=file://" + dir + "/run/dds/agent.xml " + bin_dir() + "/rogue_agent " +
                          domain.substr(0, domain.find('\n')) + " 6";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_EQ(wait_swarm(pid, 120.0), 0) << read_file(dir + "/launcher.err");
  const auto j = summary(dir + "/run");
  EXPECT_EQ(j["status"], "completed");
  // Rejected, apart from harmless duplicates (dropped_messages).
  EXPECT_GE(j["rejected_messages"]["swarm_command"].get<int>(), 6) << "6 commands claimed what is not theirs";
  EXPECT_GE(j["rejected_messages"]["swarm_hello"].get<int>(), 1) << "a second hello for robot 1";
  EXPECT_NE(read_file(dir + "/run/events.csv").find("message_rejected"), std::string::npos);
}


TEST(Forgery, SnapshotsOrdersFramesAndDisposesFromOthersAreRefusedAndTheRecordIsUnchanged) {
  // Without DDS Security: a participant on the run's domain, peered with the
  // world, the monitor and robot 1's agent, forges what only the world may send.
  const auto dir = fresh_dir("forgery");
  const std::vector<std::string> args = {"run", "--robots", "6", "--steps", "150000", "--seed", "3", "--quiet"};
  auto with_out = [&](const std::string& out) {
    auto a = args;
    a.insert(a.end(), {"--out", dir + "/" + out});
    return a;
  };
  ASSERT_EQ(run_swarm(with_out("plain")).code, 0);
  const pid_t pid = start_swarm(with_out("forged"), dir);
  const std::string run = dir + "/forged";
  ASSERT_TRUE(eventually([&] { return fs::exists(run + "/progress"); }, 60.0));
  const pid_t agent = robot_agent_pid(run, 1);
  ASSERT_GT(agent, 0);
  std::string xml = read_file(run + "/dds/watch.xml");
  std::string peers;
  for (int port : udp_ports_of(agent)) peers += "<Peer address=\"127.0.0.1:" + std::to_string(port) + "\"/>";
  // And the launcher, the process orders' reader: a forked agent holds none of
  // its sockets (an exec'd one inherited them, and with them its ports).
  for (int port : udp_ports_of(pid)) peers += "<Peer address=\"127.0.0.1:" + std::to_string(port) + "\"/>";
  ASSERT_FALSE(peers.empty());
  xml.replace(xml.find("</Peers>"), 0, peers);
  std::ofstream(dir + "/forger.xml") << xml;
  const std::string domain = read_file(run + "/dds/domain");
  const std::string cmd = "CYCLONEDDS_URI=file://" + dir + "/forger.xml " + bin_dir() + "/forger " +
                          domain.substr(0, domain.find('\n')) + " > " + dir + "/forger.out 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const bool still_running = !fs::exists(run + "/summary.json");
  ASSERT_EQ(wait_swarm(pid, 300.0), 0) << read_file(dir + "/launcher.err");
  ASSERT_TRUE(still_running) << "the run ended before the forger was done: the test proves nothing";
  EXPECT_NE(read_file(dir + "/forger.out").find("4 of 4"), std::string::npos) << read_file(dir + "/forger.out");
  const auto j = summary(run);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["agents_exited_early"], 0);
  const auto& r = j["rejected_messages"];
  EXPECT_GE(r["swarm_snapshot"].get<int>(), 1) << r.dump();
  EXPECT_GE(r["swarm_process"].get<int>(), 1) << r.dump();
  EXPECT_GE(r["swarm_frame"].get<int>(), 1) << r.dump();
  EXPECT_GE(r["swarm_hello"].get<int>(), 2) << "a second hello for robot 3, a dispose of robot 2's: " << r.dump();
  EXPECT_EQ(read_file(run + "/events.csv").find("robot_lost"), std::string::npos);
  for (const char* f : {"metrics.csv", "poses.csv"}) {
    EXPECT_EQ(read_file(dir + "/plain/" + f), read_file(run + "/" + f)) << f << " differs from the undisturbed run";
  }
  expect_no_process_left(dir);
}

TEST(BadInput, UnknownKeyWrongTypeAbsurdValueMissingFile) {
  const auto dir = fresh_dir("bad-input");
  {
    std::ofstream(dir + "/bad.yaml") << "robots: 5\nrobotz: 3\n";
    const auto r = run_swarm({"run", dir + "/bad.yaml", "--out", dir + "/run1"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("robotz"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("'3'"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  }
  for (const auto& [set, key, value] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"robots=abc", "robots", "abc"}, {"beta=-1", "beta", "-1"}, {"robots=1000000", "robots", "1000000"},
           {"noise.message_loss=2", "noise.message_loss", "2"}, {"mode=sometimes", "mode", "sometimes"}}) {
    const auto r = run_swarm({"run", "--set", set, "--out", dir + "/run2"});
    EXPECT_EQ(r.code, 2) << set;
    EXPECT_NE(r.err.find("'" + key + "'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("'" + value + "'"), std::string::npos) << r.err;
  }
  const auto r = run_swarm({"run", dir + "/missing.yaml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/run1/metrics.csv")) << "nothing was started";
  expect_no_process_left(dir);
}

std::string file_hash(const std::string& path) { return std::to_string(std::hash<std::string>{}(read_file(path))); }

TEST(Lockstep, WakingEveryAgentEveryStepChangesNothing) {
  const auto a = fresh_dir("wake-events"), b = fresh_dir("wake-every-step");
  const std::vector<std::string> common = {"run", "--robots", "10", "--steps", "4000", "--seed", "5", "--set",
                                           "sample_interval=500", "--quiet"};
  auto args_a = common, args_b = common;
  args_a.insert(args_a.end(), {"--out", a});
  args_b.insert(args_b.end(), {"--out", b, "--set", "wake_every_step=true"});
  ASSERT_EQ(run_swarm(args_a).code, 0);
  ASSERT_EQ(run_swarm(args_b).code, 0);
  EXPECT_EQ(read_file(a + "/metrics.csv"), read_file(b + "/metrics.csv"));
  EXPECT_EQ(read_file(a + "/poses.csv"), read_file(b + "/poses.csv"));
  EXPECT_LT(summary(a)["agent_wakes"].get<double>() * 5, summary(b)["agent_wakes"].get<double>())
      << "event-driven lockstep wakes agents far less often";
}

TEST(Determinism, SameSeedSameBytesUnderOtherLoadCoresAndSharding) {
  const auto a = fresh_dir("det-a"), b = fresh_dir("det-b"), c = fresh_dir("det-c");
  auto args = [](const std::string& out, const std::string& seed) {
    return std::vector<std::string>{"run", "--robots", "12", "--steps", "5000", "--seed", seed, "--set",
                                    "sample_interval=500", "--out", out, "--quiet"};
  };
  ASSERT_EQ(run_swarm(args(a, "11")).code, 0);
  {
    // The same run squeezed onto one core beside two busy processes, its agents
    // spread over three DDS domains.
    CpuLoad load(2);
    auto b_args = args(b, "11");
    b_args.insert(b_args.end(), {"--shard-size", "5"});
    ASSERT_EQ(run_swarm(b_args, 300.0, true).code, 0);
  }
  ASSERT_EQ(run_swarm(args(c, "12")).code, 0);
  for (const char* f : {"metrics.csv", "poses.csv", "events.csv"}) {
    if (std::string(f) == "events.csv") continue;  // agent_joined rows carry PIDs
    EXPECT_EQ(file_hash(a + "/" + f), file_hash(b + "/" + f)) << f;
  }
  EXPECT_NE(file_hash(a + "/poses.csv"), file_hash(c + "/poses.csv"));
}

}  // namespace
}  // namespace swarm::test

namespace swarm::test {
namespace {

TEST(Lockstep, AFrozenAgentIsWaitedForAndChangesNothing) {
  // SIGSTOP lets the agent's 1 s lease lapse while its process lives: lockstep
  // must wait for it (no robot_lost), and the record must equal an undisturbed run's.
  const auto dir = fresh_dir("frozen");
  const std::vector<std::string> common = {"run", "--robots", "6", "--steps", "60000", "--seed", "9",
                                           "--set", "sample_interval=5000", "--quiet"};
  auto a_args = common, b_args = common;
  a_args.insert(a_args.end(), {"--out", dir + "/a"});
  b_args.insert(b_args.end(), {"--out", dir + "/b"});
  const pid_t launcher = start_swarm(a_args, dir);
  long victim = 0;
  ASSERT_TRUE(eventually([&] {
    for (const auto& e : read_csv(dir + "/a/events.csv").rows) {
      if (e.size() == 4 && e[1] == "agent_joined" && e[2] == "2") victim = std::stol(e[3].substr(e[3].find("pid=") + 4));
    }
    return victim > 0;
  }, 60.0));
  // The fault: frozen for three leases. (The world, waiting for it, publishes
  // nothing meanwhile, so the record shows the lapse only afterwards.)
  ASSERT_EQ(kill(static_cast<pid_t>(victim), SIGSTOP), 0);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  kill(static_cast<pid_t>(victim), SIGCONT);
  ASSERT_EQ(wait_swarm(launcher, 240.0), 0) << read_file(dir + "/launcher.err");
  EXPECT_NE(read_file(dir + "/a/events.csv").find("lease_lapsed"), std::string::npos) << "the world noticed the lapse";
  EXPECT_EQ(read_file(dir + "/a/events.csv").find("robot_lost"), std::string::npos);
  ASSERT_EQ(run_swarm(b_args).code, 0);
  EXPECT_EQ(read_file(dir + "/a/metrics.csv"), read_file(dir + "/b/metrics.csv"));
  EXPECT_EQ(read_file(dir + "/a/poses.csv"), read_file(dir + "/b/poses.csv"));
}

}  // namespace
}  // namespace swarm::test
