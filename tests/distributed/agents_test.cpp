// swarm agents and swarm run --distributed over real processes on loopback:
// bad input gives exit 2 and one line naming the option or file, key and value;
// a run split between the two equals the same run made locally.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "harness.hpp"
#include "scenario/scenario.hpp"

namespace fs = std::filesystem;
using swarm::test::bin_dir;
using swarm::test::fresh_dir;
using swarm::test::read_file;
using swarm::test::run_swarm;

namespace {

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// A run folder as `swarm run --distributed` leaves it, without starting anything.
std::string fake_run_dir(const std::string& name, const std::string& json) {
  const std::string dir = fresh_dir(name);
  fs::create_directories(dir + "/dds");
  std::ofstream(dir + "/scenario.yaml") << swarm::scenario::to_yaml(swarm::scenario::load(std::nullopt, {"robots=10"}));
  std::ofstream(dir + "/dds/distributed.json") << json;
  return dir;
}

const char* kGoodJson =
    R"({"world":"127.0.0.1","domain":3,"shards":1,"shard_size":128,"lease_s":1.0,"robots":10,"local_ids":[0,1]})";

void expect_bad(const std::vector<std::string>& args, const std::vector<std::string>& needles) {
  const auto r = run_swarm(args, 30.0);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in: " << r.err;
}

}  // namespace

TEST(agentsCommand, BadIdsExitTwoWithOneLine) {
  const std::string dir = fake_run_dir("agents-bad-ids", kGoodJson);
  expect_bad({"agents", dir, "--ids", "5-2"}, {"--ids", "'5-2'", "reversed"});
  expect_bad({"agents", dir, "--ids", "8-12"}, {"--ids", "'8-12'", "0-9"});
  expect_bad({"agents", dir, "--ids", "x"}, {"--ids", "'x'"});
  expect_bad({"agents", dir, "--ids", "1-3"}, {"--ids", "robot 1", "local_ids"});
  expect_bad({"agents", dir, "--ids", "2-3", "--host", "nowhere"}, {"--host", "'nowhere'"});
  expect_bad({"agents", dir, "--ids", "2-3", "--world", "10.0.0"}, {"--world", "'10.0.0'"});
  // Nothing was started: no agent configuration folder, no log.
  for (const auto& e : fs::directory_iterator(dir + "/dds")) {
    EXPECT_EQ(e.path().filename().string().rfind("agents-", 0), std::string::npos) << e.path();
  }
  EXPECT_FALSE(fs::exists(dir + "/logs"));
}

TEST(agentsCommand, MissingFolderOrFileExitTwoWithOneLine) {
  const std::string dir = fresh_dir("agents-missing");
  expect_bad({"agents", dir + "/nothing-here", "--ids", "0-1"}, {"RUN_DIR", "nothing-here"});
  expect_bad({"agents", dir, "--ids", "0-1"}, {"distributed.json"});
  const std::string no_key = fake_run_dir("agents-no-key", R"({"world":"127.0.0.1","shards":1,"shard_size":128,"lease_s":1,"robots":10})");
  expect_bad({"agents", no_key, "--ids", "0-1"}, {"distributed.json", "key 'domain'"});
  const std::string wrong_robots = fake_run_dir(
      "agents-wrong-robots", R"({"world":"127.0.0.1","domain":3,"shards":1,"shard_size":128,"lease_s":1,"robots":12})");
  expect_bad({"agents", wrong_robots, "--ids", "0-1"}, {"distributed.json", "key 'robots'", "12"});
  const std::string no_scenario = fake_run_dir("agents-no-scenario", kGoodJson);
  fs::remove(no_scenario + "/scenario.yaml");
  expect_bad({"agents", no_scenario, "--ids", "2-3"}, {"scenario.yaml"});
}

TEST(agentsCommand, RunDistributedBadInputExitTwoWithOneLine) {
  const std::string dir = fresh_dir("run-distributed-bad");
  expect_bad({"run", "--distributed", "--out", dir + "/a", "--quiet"}, {"--host", "missing"});
  expect_bad({"run", "--distributed", "--host", "10.0.0", "--out", dir + "/b", "--quiet"}, {"--host", "'10.0.0'"});
  expect_bad({"run", "--distributed", "--host", "127.0.0.1", "--local-ids", "5-2", "--out", dir + "/c", "--quiet"},
             {"--local-ids", "'5-2'"});
  expect_bad({"run", "--local-ids", "0-3", "--out", dir + "/d", "--quiet"}, {"--local-ids", "--distributed"});
  EXPECT_FALSE(fs::exists(dir + "/a/dds/distributed.json"));
}

// World, monitor and robots 0-3 under `swarm run --distributed`, robots 4-7 under
// `swarm agents`, all on loopback: the lockstep record equals a local run's.
TEST(agentsCommand, SplitRunOnLoopbackEqualsLocalRun) {
  const std::string base = fresh_dir("agents-split");
  const std::vector<std::string> scen = {"--robots", "8", "--steps", "20000", "--seed", "5", "--quiet"};
  auto args = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = {"run"};
    a.insert(a.end(), scen.begin(), scen.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const auto local = run_swarm(args({"--out", base + "/local"}), 120.0);
  ASSERT_EQ(local.code, 0) << local.err;
  const std::string dist = base + "/dist";
  fs::create_directories(dist);
  const pid_t world = swarm::test::start_swarm(
      args({"--out", dist, "--distributed", "--host", "127.0.0.1", "--local-ids", "0-3", "--startup-timeout", "60"}),
      base);
  ASSERT_TRUE(swarm::test::eventually([&] { return fs::exists(dist + "/dds/distributed.json"); }, 20.0));
  const auto agents = run_swarm({"agents", dist, "--ids", "4-7"}, 60.0);
  EXPECT_EQ(agents.code, 0) << agents.err << agents.out;
  EXPECT_NE(agents.out.find("4 of 4 agents exited cleanly, 0 early"), std::string::npos) << agents.out;
  ASSERT_EQ(swarm::test::wait_swarm(world, 120.0), 0) << read_file(base + "/launcher.err");
  // The launcher told the user what to run elsewhere.
  const std::string err = read_file(base + "/launcher.err");
  EXPECT_NE(err.find("swarm agents " + dist + " --ids 4-7"), std::string::npos) << err;
  EXPECT_EQ(read_file(dist + "/metrics.csv"), read_file(base + "/local/metrics.csv"));
  EXPECT_EQ(read_file(dist + "/poses.csv"), read_file(base + "/local/poses.csv"));
  const auto j = nlohmann::json::parse(read_file(dist + "/summary.json"));
  EXPECT_TRUE(j.value("distributed", false));
  EXPECT_EQ(j["local_ids"], nlohmann::json({0, 1, 2, 3}));
  EXPECT_EQ(j.value("alive", -1), 8);
  EXPECT_EQ(j.value("agent_processes", -1), 4);
  const auto d = nlohmann::json::parse(read_file(dist + "/dds/distributed.json"));
  EXPECT_EQ(d.value("world", ""), "127.0.0.1");
  EXPECT_EQ(d.value("robots", 0), 8);
  // swarm agents wrote its own configuration and log.
  int configs = 0;
  for (const auto& e : fs::directory_iterator(dist + "/dds")) configs += e.path().filename().string().rfind("agents-", 0) == 0;
  EXPECT_EQ(configs, 1);
}

// A SIGTERM that reaches robot_agent before its handler (as under a busy
// scheduler, right after swarm agents started it) is a stop, exit 0, not a
// death by the signal: the launcher starts it with SIGTERM blocked, and here
// the signal is already pending at exec.
TEST(robotAgent, ASigtermPendingAtItsStartIsAStop) {
  const std::string dir = fake_run_dir("agent-pending-term", kGoodJson);
  const std::string exe = bin_dir() + "/robot_agent";
  const std::string scen = dir + "/scenario.yaml";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    sigset_t term;
    sigemptyset(&term);
    sigaddset(&term, SIGTERM);
    sigprocmask(SIG_BLOCK, &term, nullptr);
    raise(SIGTERM);  // pending, and still pending after exec
    execl(exe.c_str(), exe.c_str(), "--scenario", scen.c_str(), "--id", "2", "--domain", "7", static_cast<char*>(nullptr));
    _exit(127);
  }
  const int code = swarm::test::wait_swarm(pid, 60.0);
  if (code == -1) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  EXPECT_EQ(code, 0) << "robot_agent did not stop on a SIGTERM pending at its start (-1: still running after 60 s)";
}

// SIGTERM (or Ctrl-C) to swarm agents reaches its agents: all stop, none is left behind.
TEST(agentsCommand, SigtermStopsEveryAgentItStarted) {
  // A world that is nowhere (TEST-NET-1): the agents wait for it until told to stop.
  const std::string dir = fake_run_dir(
      "agents-sigterm",
      R"({"world":"192.0.2.1","domain":7,"shards":1,"shard_size":128,"lease_s":1.0,"robots":10,"local_ids":[]})");
  const pid_t pid = swarm::test::start_swarm({"agents", dir, "--ids", "0-2,7", "--host", "127.0.0.1"}, dir);
  ASSERT_TRUE(swarm::test::eventually([&] { return swarm::test::processes_with(dir + "/scenario.yaml").size() == 4; }, 20.0))
      << read_file(dir + "/launcher.err");
  kill(pid, SIGTERM);
  EXPECT_EQ(swarm::test::wait_swarm(pid, 20.0), 130);
  EXPECT_TRUE(swarm::test::eventually([&] { return swarm::test::processes_with(dir + "/scenario.yaml").empty(); }, 5.0));
  const std::string out = read_file(dir + "/launcher.out");
  EXPECT_NE(out.find("4 of 4 agents exited cleanly, 0 early (interrupted)"), std::string::npos) << out;
  // Its own Cyclone configuration: this host's address, the world as the only peer.
  std::string xml;
  for (const auto& e : fs::directory_iterator(dir + "/dds")) {
    if (e.path().filename().string().rfind("agents-", 0) == 0) xml = read_file((e.path() / "agent-0.xml").string());
  }
  EXPECT_NE(xml.find("<NetworkInterface address=\"127.0.0.1\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Peer address=\"192.0.2.1:"), std::string::npos) << xml;
}
