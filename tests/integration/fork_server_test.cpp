// The agents' fork server (deploy/process/fork_server.hpp, launcher/fleet.cpp)
// over real processes: forked agents record what exec'd ones do, byte for
// byte, process faults included; each robot is an OS process of its own, a
// child of its launcher, with an exec'd child's surroundings, and dies with
// the launcher; a bad fork-server situation is one line.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <algorithm>
#include <set>
#include <sstream>

#include "harness.hpp"
#include "process/fork_server.hpp"

using namespace swarm::test;
namespace fs = std::filesystem;
namespace proc = swarm::process;

namespace {

/// Field `n` (1-based) of /proc/PID/stat (the command name, field 2, holds no ')').
std::string stat_field(pid_t pid, int n) {
  const std::string s = read_file("/proc/" + std::to_string(pid) + "/stat");
  const auto close = s.rfind(')');
  if (close == std::string::npos) return "";
  std::istringstream in(s.substr(close + 2));
  std::string f;
  for (int i = 3; i <= n && in >> f; ++i) {
  }
  return f;
}

std::string status_line(pid_t pid, const std::string& key) {
  std::istringstream in(read_file("/proc/" + std::to_string(pid) + "/status"));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return line.substr(key.size() + 1);
  }
  return "";
}

std::set<std::string> socket_links(pid_t pid) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const auto link = fs::read_symlink(fd.path(), ec).string();
    if (link.rfind("socket:", 0) == 0) out.insert(link);
  }
  return out;
}

nlohmann::json summary_of(const std::string& dir) { return nlohmann::json::parse(read_file(dir + "/summary.json")); }

}  // namespace

TEST(ForkServer, ForkedAgentsRecordWhatExecdOnesDoKilledFrozenAndRestartedIncluded) {
  const auto dir = fresh_dir("fork_vs_exec");
  const std::vector<std::string> common = {
      "run", "--robots", "12", "--steps", "8000", "--seed", "5", "--set", "sample_interval=250",
      "--set",
      "faults=[{at: 1500, duration: 2000, kind: kill, robot: 3}, {at: 2500, duration: 1500, kind: freeze, robot: 7},"
      " {at: 5000, kind: restart, robot: 9}]",
      "--quiet"};
  auto a = common, b = common;
  a.insert(a.end(), {"--agent-spawn", "fork", "--out", dir + "/fork"});
  b.insert(b.end(), {"--agent-spawn", "exec", "--out", dir + "/exec"});
  const auto ra = run_swarm(a);
  ASSERT_EQ(ra.code, 0) << ra.err;
  const auto rb = run_swarm(b);
  ASSERT_EQ(rb.code, 0) << rb.err;
  EXPECT_EQ(summary_of(dir + "/fork").value("agent_spawn", ""), "fork");
  EXPECT_EQ(summary_of(dir + "/exec").value("agent_spawn", ""), "exec");
  EXPECT_EQ(read_file(dir + "/fork/metrics.csv"), read_file(dir + "/exec/metrics.csv"));
  EXPECT_EQ(read_file(dir + "/fork/poses.csv"), read_file(dir + "/exec/poses.csv"));
  // The faults were carried out on forked processes: a fresh PID for each restarted robot.
  for (const std::string run : {"fork", "exec"}) {
    const auto es = events_of(dir + "/" + run);
    for (int robot : {3, 9}) {
      const auto joins = find(es, "agent_joined", robot);
      ASSERT_EQ(joins.size(), 2u) << run << ": robot " << robot << " joined once, then once restarted";
      EXPECT_NE(joins[0].detail, joins[1].detail) << run << ": a fresh process";
    }
    EXPECT_EQ(find(es, "robot_frozen", 7).size(), 1u) << run;
    const std::string log = read_file(dir + "/" + run + "/logs/launcher.log");
    EXPECT_NE(log.find("killed robot 3"), std::string::npos) << log;
    EXPECT_NE(log.find("froze robot 7"), std::string::npos) << log;
    EXPECT_NE(log.find("restarted robot 9"), std::string::npos) << log;
    EXPECT_EQ(log.find("fork server (pid"), std::string::npos) << log;
  }
}

TEST(ForkServer, EachRobotIsAProcessOfItsOwnAChildOfTheLauncherAndDiesWithIt) {
  const auto dir = fresh_dir("fork_processes");
  const pid_t launcher = start_swarm({"run", "--robots", "6", "--steps", "1000000", "--mode", "realtime", "--out",
                                      dir + "/run", "--quiet"},
                                     dir);
  ASSERT_GT(launcher, 0);
  ASSERT_TRUE(eventually([&] { return fs::exists(dir + "/run/progress"); }, 60.0)) << "the run did not start";
  // The server: one, the launcher's child, single-threaded.
  std::vector<pid_t> servers;
  for (pid_t p : processes_with("--fork-server")) {
    if (stat_field(p, 4) == std::to_string(launcher)) servers.push_back(p);
  }
  ASSERT_EQ(servers.size(), 1u);
  const pid_t server = servers[0];
  EXPECT_EQ(status_line(server, "Threads"), "\t1");
  const auto server_sockets = socket_links(server);
  std::set<pid_t> robots;
  for (int id = 0; id < 6; ++id) {
    const pid_t p = robot_agent_pid(dir + "/run", id);
    ASSERT_GT(p, 0) << "robot " << id << " has no process whose command line names it";
    EXPECT_NE(p, server);
    robots.insert(p);
    EXPECT_EQ(stat_field(p, 4), std::to_string(launcher)) << "robot " << id << "'s parent is its launcher";
    EXPECT_NE(status_line(p, "Threads"), "\t1") << "its own Cyclone threads";
    // SIGINT ignored as the launcher's exec'd children ignore it; SIGTERM unblocked by the agent.
    EXPECT_EQ(status_line(p, "SigBlk"), "\t0000000000000000");
    for (const auto& s : socket_links(p)) EXPECT_EQ(server_sockets.count(s), 0u) << "robot " << id << " holds " << s;
  }
  EXPECT_EQ(robots.size(), 6u) << "six processes, six PIDs";
  // SIGKILL of the launcher: the server and every robot go with it.
  kill(launcher, SIGKILL);
  EXPECT_EQ(wait_swarm(launcher, 30.0), 128 + SIGKILL);
  EXPECT_TRUE(eventually([&] { return processes_with(dir + "/run/").empty(); }, 20.0))
      << processes_with(dir + "/run/").size() << " processes of the run left";
  EXPECT_TRUE(eventually([&] { return kill(server, 0) != 0; }, 20.0));
}

TEST(ForkServer, ForkAskedForAnotherProgramIsOneLineAndExitTwo) {
  const auto dir = fresh_dir("fork_bad");
  const auto r = run_swarm({"run", "--robots", "3", "--steps", "100", "--agent-spawn", "fork", "--set",
                            "agent_command=[neighbour_keeper]", "--out", dir + "/run", "--quiet"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--agent-spawn: value 'fork'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("neighbour_keeper"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const auto bad = run_swarm({"run", "--robots", "3", "--agent-spawn", "sometimes", "--out", dir + "/run2"});
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("--agent-spawn"), std::string::npos) << bad.err;
}

TEST(ForkServer, AServerThatIsGoneIsOneLine) {
  const auto [mine, theirs] = proc::fork_socket();
  proc::Spawn s;
  s.argv = {"/bin/true"};
  s.pass_fd = theirs;
  const pid_t server = proc::spawn(s);
  close(theirs);
  ASSERT_TRUE(proc::reap(server, true));
  proc::ForkClient client(mine, server, "the agents' fork server");
  proc::Spawn child;
  child.argv = {"/bin/true"};
  try {
    client.fork(proc::request_for(child), 10.0);
    FAIL() << "a server that exited forked a child";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the agents' fork server (pid " + std::to_string(server) + ") is gone"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(ForkServer, AChildGetsWhatAnExecWouldGiveItAndIsTheRequestersToReap) {
  const auto dir = fresh_dir("fork_child");
  proc::become_subreaper();
  const auto [mine, theirs] = proc::fork_socket();
  const pid_t server = fork();
  ASSERT_GE(server, 0);
  if (server == 0) {
    close(mine);
    const std::string out = dir + "/child.txt";
    _exit(proc::serve_forks(theirs, nullptr, 0, [&](std::vector<std::string>& argv) {
      // The descriptors first, before this callback opens any of its own.
      std::string fds;
      std::error_code ec;
      for (const auto& fd : fs::directory_iterator("/proc/self/fd", ec)) fds += "fd " + fd.path().filename().string() + "\n";
      std::ofstream f(out);
      f << "argv";
      for (const auto& a : argv) f << " " << a;
      f << "\nppid " << getppid() << "\npgid_is_pid " << (getpgrp() == getpid()) << "\n";
      for (char** e = environ; *e; ++e) f << "env " << *e << "\n";
      f << fds;
      f << "cwd " << fs::current_path().string() << "\n";
      f << "blk" << status_line(getpid(), "SigBlk") << "\nign" << status_line(getpid(), "SigIgn") << "\n";
      std::printf("to the log\n");
      return 7;
    }));
  }
  close(theirs);
  auto client = std::make_optional<proc::ForkClient>(mine, server, "test fork server");
  proc::ForkRequest r;
  r.argv = {"prog", "--id", "4"};
  r.env = {"A=1", "B=two words"};
  r.cwd = "/tmp";
  r.log = dir + "/child.log";
  r.niceness = 3;
  r.reaper = getpid();
  r.blocked = std::uint64_t{1} << (SIGTERM - 1);
  r.ignored = (std::uint64_t{1} << (SIGINT - 1)) | (std::uint64_t{1} << (SIGQUIT - 1));
  const pid_t child = client->fork(r);
  ASSERT_GT(child, 0);
  EXPECT_NE(child, server);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child) << "the child is this process's to reap";
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7);
  const std::string got = read_file(dir + "/child.txt");
  EXPECT_NE(got.find("argv prog --id 4\n"), std::string::npos) << got;
  EXPECT_NE(got.find("ppid " + std::to_string(getpid()) + "\n"), std::string::npos) << got;
  EXPECT_NE(got.find("pgid_is_pid 1\n"), std::string::npos) << got;
  EXPECT_NE(got.find("env A=1\nenv B=two words\nfd"), std::string::npos) << "exactly the request's environment: " << got;
  EXPECT_EQ(got.find("env ", got.find("env B=") + 1), std::string::npos) << got;
  // 0, 1, 2 and the directory listing's own descriptor; nothing of the server's.
  std::set<std::string> fds;
  std::istringstream in(got);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("fd ", 0) == 0) fds.insert(line.substr(3));
  }
  EXPECT_EQ(fds.size(), 4u) << got;
  EXPECT_NE(got.find("cwd /tmp\n"), std::string::npos) << got;
  EXPECT_NE(got.find("blk\t0000000000004000\n"), std::string::npos) << got;
  EXPECT_NE(got.find("ign\t0000000000000006\n"), std::string::npos) << got;
  EXPECT_EQ(read_file(dir + "/child.log"), "to the log\n");
  // Closing the socket ends the server, cleanly.
  client.reset();  // closes its descriptor: the server reads end-of-file
  ASSERT_EQ(waitpid(server, &status, 0), server);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}
