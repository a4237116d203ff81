// deploy/process/fork_server.hpp's pure part: a fork request's encoding and
// what request_for takes from this process (no fork, no server).
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>

#include "process/fork_server.hpp"

namespace proc = swarm::process;

namespace {
proc::ForkRequest sample() {
  proc::ForkRequest r;
  r.argv = {"/bin/robot_agent", "--scenario", "/runs/a b/scenario.yaml", "--id", "17", ""};
  r.env = {"A=1", "WITH,COMMA=x:y,z", "EMPTY="};
  r.cwd = "/tmp";
  r.log = "/runs/a b/logs/agents.log";
  r.niceness = -3;
  r.reaper = 4242;
  r.group = 4243;
  r.death_signal = SIGKILL;
  r.blocked = std::uint64_t{1} << 63;
  r.ignored = 6;
  return r;
}
}  // namespace

TEST(ForkRequest, EncodeThenDecodeGivesItBack) {
  const auto r = sample();
  const auto back = proc::decode(proc::encode(r));
  ASSERT_TRUE(back);
  EXPECT_TRUE(*back == r);
}

TEST(ForkRequest, AnythingElseIsNoRequest) {
  const std::string m = proc::encode(sample());
  EXPECT_FALSE(proc::decode(""));
  EXPECT_FALSE(proc::decode("hello"));
  for (std::size_t cut : {std::size_t{1}, m.size() / 2, m.size() - 1}) EXPECT_FALSE(proc::decode(m.substr(0, cut))) << cut;
  EXPECT_FALSE(proc::decode(m + "1:x,")) << "trailing fields";
  std::string other = m;
  other[other.find("swarm-fork-1") + 11] = '9';
  EXPECT_FALSE(proc::decode(other)) << "another version";
  auto noargv = sample();
  noargv.argv.clear();
  EXPECT_FALSE(proc::decode(proc::encode(noargv)));
  auto noreaper = sample();
  noreaper.reaper = 0;
  EXPECT_FALSE(proc::decode(proc::encode(noreaper)));
  std::string huge = m;
  huge.replace(huge.find("6:"), 2, "99999999999999999999:");
  EXPECT_FALSE(proc::decode(huge));
}

TEST(ForkRequest, RequestForGivesWhatAnExecFromHereWould) {
  setenv("SWARM_FORK_TEST_A", "inherited", 1);
  setenv("SWARM_FORK_TEST_B", "kept", 1);
  struct sigaction ign {};
  ign.sa_handler = SIG_IGN;
  struct sigaction old_quit {};
  sigaction(SIGQUIT, &ign, &old_quit);
  proc::Spawn s;
  s.argv = {"/bin/x", "--id", "1"};
  s.env = {"SWARM_FORK_TEST_A=extra", "SWARM_FORK_TEST_C=new"};
  s.log = "/tmp/l";
  s.nice = 2;
  s.group = 77;
  s.hold_sigterm = true;
  s.ignore_sigint = true;
  const auto r = proc::request_for(s);
  sigaction(SIGQUIT, &old_quit, nullptr);
  EXPECT_EQ(r.argv, s.argv);
  EXPECT_EQ(std::count(r.env.begin(), r.env.end(), "SWARM_FORK_TEST_A=extra"), 1) << "an extra replaces the inherited value";
  EXPECT_EQ(std::count(r.env.begin(), r.env.end(), "SWARM_FORK_TEST_A=inherited"), 0);
  EXPECT_EQ(std::count(r.env.begin(), r.env.end(), "SWARM_FORK_TEST_B=kept"), 1);
  EXPECT_EQ(std::count(r.env.begin(), r.env.end(), "SWARM_FORK_TEST_C=new"), 1);
  EXPECT_EQ(r.reaper, getpid());
  EXPECT_EQ(r.group, 77);
  EXPECT_EQ(r.log, "/tmp/l");
  EXPECT_TRUE(r.blocked & (std::uint64_t{1} << (SIGTERM - 1)));
  EXPECT_TRUE(r.ignored & (std::uint64_t{1} << (SIGINT - 1)));
  EXPECT_TRUE(r.ignored & (std::uint64_t{1} << (SIGQUIT - 1))) << "ignored here, ignored after an exec";
  s.default_signals = true;
  s.ignore_sigint = false;
  sigaction(SIGPIPE, &ign, nullptr);
  const auto d = proc::request_for(s);
  signal(SIGPIPE, SIG_DFL);
  EXPECT_FALSE(d.ignored & (std::uint64_t{1} << (SIGPIPE - 1))) << "default_signals puts SIGPIPE back";
}
