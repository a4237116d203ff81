// Your own robot program (robot_agent/sdk, the scenario's agent_command), end
// to end: the example controller (robot_agent/examples/neighbour_keeper) as
// every robot of real runs over real DDS, supervised like robot_agent: killed,
// frozen and restarted by the fault timeline, its lockstep records a function
// of the seed; a bad agent_command refused before anything starts.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "harness.hpp"

namespace swarm::test {
namespace {

namespace fs = std::filesystem;

long pid_of(const std::vector<Event>& es, int robot, std::size_t nth = 0) {
  const auto joins = find(es, "agent_joined", robot);
  if (joins.size() <= nth) return 0;
  return std::stol(joins[nth].detail.substr(joins[nth].detail.find("pid=") + 4));
}

char state_of(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = all.rfind(')');
  return close == std::string::npos || close + 2 >= all.size() ? '?' : all[close + 2];
}

/// A process's command line, its arguments joined by spaces.
std::string cmdline_of(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline");
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : all) {
    if (c == '\0') c = ' ';
  }
  return all;
}

std::string status_of(const std::string& dir) {
  return nlohmann::json::parse(read_file(dir + "/summary.json")).value("status", "?");
}

std::size_t lines_of(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n' ? 1 : 0;
  return n + (!text.empty() && text.back() != '\n' ? 1 : 0);
}

TEST(SdkProgram, LockstepRunIsDeterministicAndKilledFrozenAndRestartedLikeTheBuiltInAgent) {
  const auto dir = fresh_dir("sdk_lockstep");
  const std::vector<std::string> common = {
      "run", "--robots", "10", "--steps", "9000", "--seed", "11", "--set", "sample_interval=500",
      "--set", "agent_command=[neighbour_keeper, --k, 4, --wander, 0.2]",
      "--set",
      "faults=[{at: 2000, duration: 3000, kind: kill, robot: 3}, {at: 1000, duration: 2000, kind: freeze, robot: 2},"
      " {at: 6000, kind: restart, robot: 6}]",
      "--quiet"};
  auto a = common, b = common;
  a.insert(a.end(), {"--out", dir + "/a"});
  b.insert(b.end(), {"--out", dir + "/b"});
  const auto ra = run_swarm(a);
  ASSERT_EQ(ra.code, 0) << ra.err;
  EXPECT_EQ(status_of(dir + "/a"), "completed");
  EXPECT_EQ(nlohmann::json::parse(read_file(dir + "/a/summary.json")).value("robot_program", "?"), "neighbour_keeper")
      << "the summary names the program that drove the robots";
  const std::string scenario = read_file(dir + "/a/scenario.yaml");
  const auto key = scenario.find("agent_command:");
  ASSERT_NE(key, std::string::npos) << scenario;
  const auto line = scenario.substr(key, scenario.find('\n', key) - key);
  for (const char* w : {"neighbour_keeper", "--k", "4", "--wander", "0.2"}) {
    EXPECT_NE(line.find(w), std::string::npos) << "the resolved scenario names the program and its arguments: " << line;
  }

  // Every robot is the example with its argument: it reports its target k = 4 as beta
  // (the built-in beta robots report 2), and its count of neighbours as degree.
  const auto poses = read_csv(dir + "/a/poses.csv");
  const int cb = poses.column("beta"), cd = poses.column("degree"), cs = poses.column("state"),
            ca = poses.column("alive");
  ASSERT_GE(cb, 0);
  ASSERT_GT(poses.rows.size(), 100u);
  std::set<std::string> states;
  long long degrees = 0;
  for (const auto& r : poses.rows) {
    if (r[static_cast<std::size_t>(ca)] != "1") continue;  // a dead robot's status is blank
    EXPECT_EQ(std::stod(r[static_cast<std::size_t>(cb)]), 4.0);
    degrees += std::stoll(r[static_cast<std::size_t>(cd)]);
    states.insert(r[static_cast<std::size_t>(cs)]);
  }
  EXPECT_GT(degrees, 0) << "the robots hear each other through the world";
  for (const auto& st : states) EXPECT_TRUE(st == "0" || st == "1" || st == "2" || st == "3") << "state " << st;

  const auto es = events_of(dir + "/a");
  // Killed at 2000, restarted at its end (5000): lost, then back with a fresh process.
  ASSERT_EQ(find(es, "robot_lost", 3).size(), 1u);
  EXPECT_EQ(find(es, "robot_lost", 3)[0].step, 2000);
  ASSERT_EQ(find(es, "robot_back", 3).size(), 1u);
  EXPECT_EQ(find(es, "robot_back", 3)[0].step, 5000);
  ASSERT_EQ(find(es, "agent_joined", 3).size(), 2u);
  EXPECT_NE(pid_of(es, 3, 0), pid_of(es, 3, 1));
  // Frozen from 1000 to 3000, and not taken for lost.
  ASSERT_EQ(find(es, "robot_frozen", 2).size(), 1u);
  EXPECT_EQ(find(es, "robot_frozen", 2)[0].step, 1000);
  ASSERT_EQ(find(es, "robot_thawed", 2).size(), 1u);
  EXPECT_EQ(find(es, "robot_thawed", 2)[0].step, 3000);
  EXPECT_TRUE(find(es, "robot_lost", 2).empty());
  // Restarted at 6000: a fresh process with the same id.
  EXPECT_EQ(find(es, "restart_requested", 6).size(), 1u);
  ASSERT_EQ(find(es, "agent_joined", 6).size(), 2u);
  EXPECT_NE(pid_of(es, 6, 0), pid_of(es, 6, 1));
  ASSERT_EQ(find(es, "robot_back", 6).size(), 1u);
  const std::string log = read_file(dir + "/a/logs/launcher.log");
  EXPECT_NE(log.find("froze robot 2"), std::string::npos) << log;
  EXPECT_NE(log.find("thawed robot 2"), std::string::npos) << log;
  for (const auto& r : read_csv(dir + "/a/metrics.csv").rows) {
    const long long step = std::stoll(r[0]);
    EXPECT_EQ(r[2], (step >= 2000 && step < 5000) ? "9" : "10") << "alive at " << step;
  }

  // The same seed and timeline give the same record, kill, freeze and restarts included.
  const auto rb = run_swarm(b);
  ASSERT_EQ(rb.code, 0) << rb.err;
  EXPECT_EQ(read_file(dir + "/a/metrics.csv"), read_file(dir + "/b/metrics.csv"));
  EXPECT_EQ(read_file(dir + "/a/poses.csv"), read_file(dir + "/b/poses.csv"));
}

TEST(SdkProgram, RealtimeProcessesAreTheProgramAndAFreezeStopsThem) {
  const auto dir = fresh_dir("sdk_realtime");
  const auto run = dir + "/run";
  // Robot 1 frozen for 300 steps (3 s of wall time at 10 ms a step).
  const pid_t launcher = start_swarm({"run", "--robots", "6", "--steps", "1500", "--mode", "realtime", "--seed", "3",
                                      "--set", "sample_interval=100", "--set", "agent_command=neighbour_keeper --k 2",
                                      "--set", "faults=[{at: 400, duration: 300, kind: freeze, robot: 1}]",
                                      "--out", run, "--quiet"},
                                     dir);
  ASSERT_TRUE(eventually([&] { return pid_of(events_of(run), 1) > 0; }, 60.0)) << read_file(dir + "/launcher.err");
  const long agent = pid_of(events_of(run), 1);
  const std::string cmd = cmdline_of(agent);
  EXPECT_NE(cmd.find("/neighbour_keeper --k 2 --scenario "), std::string::npos) << cmd;
  EXPECT_NE(cmd.find(" --id 1 --domain "), std::string::npos) << cmd;
  EXPECT_TRUE(eventually([&] { return state_of(agent) == 'T'; }, 30.0)) << "robot 1's program was not stopped";
  EXPECT_TRUE(eventually([&] { return state_of(agent) != 'T'; }, 15.0)) << "robot 1's program was not thawed";
  ASSERT_EQ(wait_swarm(launcher, 120.0), 0) << read_file(dir + "/launcher.err");
  const auto es = events_of(run);
  EXPECT_EQ(find(es, "robot_frozen", 1).size(), 1u);
  EXPECT_EQ(find(es, "robot_thawed", 1).size(), 1u);
  EXPECT_TRUE(find(es, "robot_lost").empty()) << "frozen is not lost";
  EXPECT_EQ(status_of(run), "completed");
  EXPECT_TRUE(processes_with(run).empty()) << "no robot program outlives its run";
}

TEST(SdkProgram, AProgramThatRefusesItsArgumentsEndsTheRunWithItsFirstErrorLineAndExitTwo) {
  const auto dir = fresh_dir("sdk_refused");
  const auto r = run_swarm({"run", "--robots", "6", "--steps", "2000", "--set", "agent_command=[neighbour_keeper, --kk, 3]",
                            "--out", dir + "/run"},
                           120.0);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  // The program's own line, on the launcher's stderr (not only in agents.log).
  EXPECT_NE(r.err.find("swarm: the robot program refused its input: 6 agents exited with code 2; neighbour_keeper said: "
                       "neighbour_keeper: "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--kk"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("6 robots, program neighbour_keeper, lockstep"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read_file(dir + "/run/summary.json"));
  EXPECT_EQ(j.value("status", "?"), "failed");
  EXPECT_EQ(j.value("robot_program", "?"), "neighbour_keeper");
  EXPECT_NE(j.value("message", "").find("--kk"), std::string::npos) << j.dump();
  EXPECT_TRUE(processes_with(dir + "/run").empty());
}

TEST(SdkProgram, BadAgentCommandIsOneLineAndStartsNothing) {
  const auto dir = fresh_dir("sdk_bad");
  struct Case {
    std::string value, needle;
  };
  for (const Case& c : {Case{"no_such_robot_program", "no executable 'no_such_robot_program'"},
                        Case{"/nonexistent/robot", "'/nonexistent/robot' is not an executable file"},
                        Case{"[]", "expected a program and its arguments"},
                        Case{"{program: robot_agent}", "expected a program and its arguments"},
                        Case{"[robot_agent, [1]]", "agent_command[1]"}}) {
    const auto out = dir + "/" + std::to_string(std::hash<std::string>{}(c.value));
    const auto r = run_swarm({"run", "--robots", "3", "--steps", "100", "--set", "agent_command=" + c.value, "--out", out});
    EXPECT_EQ(r.code, 2) << c.value << ": " << r.err;
    EXPECT_EQ(lines_of(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("key 'agent_command"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "nothing started: no run folder for " << c.value;
  }
}

TEST(SdkProgram, ItsOwnBadArgumentsExitTwoWithOneLine) {
  const auto dir = fresh_dir("sdk_args");
  {
    std::ofstream(dir + "/scenario.yaml") << "robots: 10\n";
  }
  const std::string exe = bin_dir() + "/neighbour_keeper";
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  for (const Case& c : {Case{{"--k", "x"}, "--k: value 'x': expected an integer"},
                        Case{{"--k", "10"}, "--k: value '10': out of range [0, 9]"},
                        Case{{"--wander=2"}, "--wander: value '2"},
                        Case{{"--colour", "red"}, "--colour: unknown option"},
                        Case{{"stray"}, "argument 'stray'"},
                        Case{{"--k", "2", "--k", "3"}, "--k: given twice"}}) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--scenario", dir + "/scenario.yaml", "--id", "0"});
    const auto r = run_program(exe, args, 30.0);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(lines_of(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
  }
  // The launcher's own arguments are checked as robot_agent checks them.
  const auto out = run_program(exe, {"--scenario", dir + "/scenario.yaml", "--id", "12"}, 30.0);
  EXPECT_EQ(out.code, 2) << out.err;
  EXPECT_EQ(lines_of(out.err), 1u) << out.err;
  EXPECT_NE(out.err.find("--id 12 is outside the run's robots 0..9"), std::string::npos) << out.err;
}

}  // namespace
}  // namespace swarm::test
