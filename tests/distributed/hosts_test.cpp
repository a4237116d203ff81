// Unit tests of `swarm run --hosts`'s pure part (launcher/hosts.hpp): the
// hosts file, the split of the robot ids, the SSH command lines and scripts.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "launcher/hosts.hpp"

using namespace swarm::launcher::hosts;

namespace {

const char* kGood = R"(
ssh_config: lab/ssh_config
world: {address: 10.0.0.1, agents: 2}
hosts:
  - {name: a, address: 10.0.0.2, ssh: lab-a, user: bob, port: 2222, swarm: /opt/s/bin/swarm, dir: /tmp/r, agents: 3}
  - {address: 10.0.0.3, weight: 2}
  - {address: 10.0.0.4}
)";

std::string error_of(const std::string& text) {
  try {
    parse_hosts(text, "h.yaml", "/here/bin/swarm");
  } catch (const HostsError& e) {
    return e.what();
  }
  return "";
}

std::vector<int> range(int a, int b) {
  std::vector<int> v;
  for (int i = a; i <= b; ++i) v.push_back(i);
  return v;
}

}  // namespace

TEST(HostsFile, ReadsEveryKeyAndDefaults) {
  const HostsFile f = parse_hosts(kGood, "/x/h.yaml", "/here/bin/swarm");
  EXPECT_EQ(f.ssh_config, "/x/lab/ssh_config");
  EXPECT_EQ(f.world_address, "10.0.0.1");
  EXPECT_EQ(f.world_agents.value_or(-1), 2);
  ASSERT_EQ(f.hosts.size(), 3u);
  const Host& a = f.hosts[0];
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(a.ssh, "lab-a");
  EXPECT_EQ(a.user, "bob");
  EXPECT_EQ(a.port, 2222);
  EXPECT_EQ(a.swarm, "/opt/s/bin/swarm");
  EXPECT_EQ(a.dir, "/tmp/r");
  EXPECT_EQ(a.agents.value_or(-1), 3);
  const Host& b = f.hosts[1];
  EXPECT_EQ(b.name, "10.0.0.3");
  EXPECT_EQ(b.ssh, "10.0.0.3");
  EXPECT_EQ(b.swarm, "/here/bin/swarm");
  EXPECT_EQ(b.dir, "swarm-runs");
  EXPECT_EQ(b.port, 0);
  EXPECT_DOUBLE_EQ(b.weight.value_or(-1), 2.0);
  EXPECT_FALSE(f.hosts[2].agents || f.hosts[2].weight);
}

TEST(HostsFile, BadInputIsOneLineNamingFileKeyAndValue) {
  struct Case {
    const char* text;
    const char* key;
    const char* value;
  };
  const std::vector<Case> cases = {
      {"hosts: [{address: 10.0.0.2, agnets: 3}]", "hosts[0].agnets", "3"},
      {"hosts: [{address: 10.0.0.300}]", "hosts[0].address", "10.0.0.300"},
      {"hosts: [{ssh: x}]", "hosts[0].address", ""},
      {"hosts: [{address: 10.0.0.2, agents: -1}]", "hosts[0].agents", "-1"},
      {"hosts: [{address: 10.0.0.2, agents: two}]", "hosts[0].agents", "two"},
      {"hosts: [{address: 10.0.0.2, weight: -2}]", "hosts[0].weight", "-2"},
      {"hosts: [{address: 10.0.0.2, agents: 1, weight: 2}]", "hosts[0].weight", "2"},
      {"hosts: [{address: 10.0.0.2, port: 70000}]", "hosts[0].port", "70000"},
      {"hosts: [{address: 10.0.0.2, name: 'a b'}]", "hosts[0].name", "a b"},
      {"hosts: [{address: 10.0.0.2, ssh: -oProxyCommand=x}]", "hosts[0].ssh", "-oProxyCommand=x"},
      {"hosts: [{address: 10.0.0.2, swarm: /opt/bin/robot_agent}]", "hosts[0].swarm", "/opt/bin/robot_agent"},
      {"hosts: [{address: 10.0.0.2}, {address: 10.0.0.2}]", "hosts[1].address", "10.0.0.2"},
      {"hosts: [{address: 10.0.0.2, name: a}, {address: 10.0.0.3, name: a}]", "hosts[1].name", "a"},
      {"world: {address: 10.0.0.2}\nhosts: [{address: 10.0.0.2}]", "hosts[0].address", "10.0.0.2"},
      {"world: {adress: 10.0.0.1}\nhosts: [{address: 10.0.0.2}]", "world.adress", "10.0.0.1"},
      {"hosts: []", "hosts", "[]"},
      {"hosts: 3", "hosts", "3"},
      {"world: {agents: 2}", "hosts", ""},
      {"host: [{address: 10.0.0.2}]", "host", "[{address: 10.0.0.2}]"},
      {"- 1", "(file)", "[1]"},
      {"? [a]\n: 1\nhosts: [{address: 10.0.0.2}]", "(file).?", "[a]"},
      {"hosts: [{address: 10.0.0.2}]\nhosts: [{address: 10.0.0.3}]", "(file).hosts", "[{address: 10.0.0.3}]"},
      {"hosts: [{address: 10.0.0.2, agents: 1, agents: 2}]", "(file).hosts[0].agents", "2"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(c.text);
    SCOPED_TRACE(c.text);
    EXPECT_EQ(e.rfind("h.yaml: key '" + std::string(c.key) + "': value '" + std::string(c.value) + "': ", 0), 0u) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_NE(error_of("hosts: [{address: 10.0.0.2\n").find("h.yaml: key '(file)'"), std::string::npos);
  EXPECT_EQ(error_of("hosts: [{address: 10.0.0.2}]"), "");
}

TEST(HostsFile, DuplicateKeysAndSecondDocumentsNameTheirLines) {
  EXPECT_NE(error_of("hosts: [{address: 10.0.0.2}]\nworld: {}\nhosts: []\n").find("given twice (lines 1 and 3)"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: [{address: 10.0.0.2}]\n---\nhosts: []\n").find("more than one YAML document (the second from line 2)"),
            std::string::npos);
}

TEST(HostsFile, OnlyARegularFileOfBoundedSizeIsRead) {
  // /dev/zero would grow the launcher without bound, a FIFO would hang it.
  for (const char* path : {"/dev/zero", "/tmp"}) {
    try {
      load_hosts(path, "/s/swarm");
      FAIL() << path;
    } catch (const HostsError& e) {
      EXPECT_EQ(std::string(e.what()), std::string(path) + ": key '(file)': value '" + path + "': not a regular file");
    }
  }
}

TEST(HostsFile, MissingFileNamesIt) {
  try {
    load_hosts("/nonexistent/h.yaml", "/s/swarm");
    FAIL() << "no error";
  } catch (const HostsError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/h.yaml: key '(file)': value '/nonexistent/h.yaml': ", 0), 0u);
  }
}

TEST(SplitIds, FixedCountsThenWeightsContiguousWorldFirst) {
  const HostsFile f = parse_hosts(kGood, "h.yaml", "/s/swarm");
  // 20 robots: world 2, a 3, then 15 by weight 2 : 1 -> 10 and 5.
  const Split s = split_ids(f, 20);
  EXPECT_EQ(s.world_ids, range(0, 1));
  ASSERT_EQ(s.host_ids.size(), 3u);
  EXPECT_EQ(s.host_ids[0], range(2, 4));
  EXPECT_EQ(s.host_ids[1], range(5, 14));
  EXPECT_EQ(s.host_ids[2], range(15, 19));
}

TEST(SplitIds, LargestRemainderAndTies) {
  HostsFile f = parse_hosts("hosts: [{address: 10.0.0.2}, {address: 10.0.0.3}, {address: 10.0.0.4}]", "h.yaml", "/s");
  // 10 over three equal weights: 4, 3, 3 (the tie goes to the earlier host).
  Split s = split_ids(f, 10);
  EXPECT_TRUE(s.world_ids.empty());
  EXPECT_EQ(s.host_ids[0].size(), 4u);
  EXPECT_EQ(s.host_ids[1].size(), 3u);
  EXPECT_EQ(s.host_ids[2].size(), 3u);
  // Every id exactly once, in order.
  std::vector<int> all;
  for (const auto& v : s.host_ids) all.insert(all.end(), v.begin(), v.end());
  EXPECT_EQ(all, range(0, 9));
  // Fewer robots than hosts: some get none.
  s = split_ids(f, 2);
  EXPECT_EQ(s.host_ids[0], std::vector<int>{0});
  EXPECT_EQ(s.host_ids[1], std::vector<int>{1});
  EXPECT_TRUE(s.host_ids[2].empty());
  // Weights 1 : 3 of 8 -> 2 and 6.
  f = parse_hosts("hosts: [{address: 10.0.0.2, weight: 1}, {address: 10.0.0.3, weight: 3}]", "h.yaml", "/s");
  s = split_ids(f, 8);
  EXPECT_EQ(s.host_ids[0], range(0, 1));
  EXPECT_EQ(s.host_ids[1], range(2, 7));
  // The world's host takes a weighted share when it asks for one.
  f = parse_hosts("world: {weight: 1}\nhosts: [{address: 10.0.0.2, weight: 1}]", "h.yaml", "/s");
  s = split_ids(f, 9);
  EXPECT_EQ(s.world_ids, range(0, 4));
  EXPECT_EQ(s.host_ids[0], range(5, 8));
}

TEST(SplitIds, CountsThatDoNotFitAreBadInput) {
  HostsFile f = parse_hosts("hosts: [{address: 10.0.0.2, agents: 5}, {address: 10.0.0.3, agents: 6}]", "h.yaml", "/s");
  try {
    split_ids(f, 10);
    FAIL() << "no error";
  } catch (const HostsError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("h.yaml: key 'hosts[1].agents': value '6': ", 0), 0u) << e.what();
  }
  try {
    split_ids(f, 12);
    FAIL() << "no error";
  } catch (const HostsError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("h.yaml: key 'hosts': value '2 hosts': ", 0), 0u) << e.what();
  }
  EXPECT_EQ(split_ids(f, 11).host_ids[1], range(5, 10));
}

TEST(Ssh, CommandLineHasNoPromptsAndQuotes) {
  const HostsFile f = parse_hosts(kGood, "/x/h.yaml", "/s/swarm");
  const auto a = ssh_argv(f, f.hosts[0], "echo hi");
  const std::vector<std::string> want = {"ssh", "-F", "/x/lab/ssh_config", "-o", "BatchMode=yes", "-o", "ConnectTimeout=5",
                                         "-o", "ServerAliveInterval=5", "-o", "ServerAliveCountMax=3", "-o",
                                         "LogLevel=ERROR", "-T", "-p", "2222", "-l", "bob", "--", "lab-a", "echo hi"};
  EXPECT_EQ(a, want);
  EXPECT_EQ(shell_quote("a'b c"), "'a'\\''b c'");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(remote_sh("echo x"), "sh -c 'echo x'");
}

TEST(Ssh, CheckOutputAndBuildComparison) {
  const std::string out =
      "ready\nclock 1000.50\nsum: " + std::string(64, 'a') + "  /s/swarm\nsum: " + std::string(64, 'b') +
      "  /s/robot_agent\nprobe-sent\n";
  const CheckOutput c = parse_check_output(out);
  EXPECT_TRUE(c.ready);
  ASSERT_TRUE(c.clock);
  EXPECT_DOUBLE_EQ(*c.clock, 1000.5);
  EXPECT_TRUE(c.probe_sent);
  ASSERT_EQ(c.sums.size(), 2u);
  const std::vector<std::string> same = {std::string(64, 'a'), std::string(64, 'b')};
  EXPECT_EQ(compare_build(BuildCheck::kChecksum, "", same, c), "");
  const std::vector<std::string> other = {std::string(64, 'a'), std::string(64, 'c')};
  EXPECT_NE(compare_build(BuildCheck::kChecksum, "", other, c).find("robot_agent"), std::string::npos);
  const CheckOutput v = parse_check_output("ready\nclock 1\nversion: swarm 1.2 (abc)\nversion-rc 0\n");
  EXPECT_EQ(compare_build(BuildCheck::kVersion, "swarm 1.2 (abc)", {}, v), "");
  EXPECT_NE(compare_build(BuildCheck::kVersion, "swarm 1.3 (def)", {}, v), "");
  const CheckOutput none = parse_check_output("ready\nclock 1\nversion: \nversion-rc 2\n");
  EXPECT_NE(compare_build(BuildCheck::kVersion, "swarm 1.2", {}, none).find("no --version"), std::string::npos);
  EXPECT_NE(compare_build(BuildCheck::kVersion, "x", {}, parse_check_output("ready\nclock 1\nnobin\n")), "");
}

TEST(Ssh, ScriptsNameWhatTheyUse) {
  const HostsFile f = parse_hosts(kGood, "/x/h.yaml", "/s/swarm");
  const std::string check = check_script(f.hosts[0], "10.0.0.1", 4321, "tok");
  EXPECT_NE(check.find("S='/opt/s/bin/swarm'"), std::string::npos);
  EXPECT_NE(check.find("sha256sum"), std::string::npos);
  EXPECT_NE(check.find("'tok' '10.0.0.1' 4321"), std::string::npos);
  EXPECT_NE(check.find("--version"), std::string::npos);
  const std::string run = agents_script(f.hosts[0], "/tmp/r/run1", range(2, 4), "10.0.0.1", "MARK");
  EXPECT_EQ(run.rfind("read -r cmd n || exit 0; [ \"$cmd\" = go ] || exit 0\n", 0), 0u);
  EXPECT_NE(run.find("head -c \"$n\" | tar -x"), std::string::npos);
  EXPECT_NE(check.find("echo checked"), std::string::npos);
  EXPECT_NE(run.find("agents . --ids 2-4 --host '10.0.0.2' --world '10.0.0.1' --stop-on-stdin-eof"), std::string::npos);
  EXPECT_NE(run.find("echo 'MARK'"), std::string::npos);
  EXPECT_EQ(remote_run_dir(f.hosts[0], "runs/split/"), "/tmp/r/split");
  EXPECT_EQ(remote_run_dir(f.hosts[1], "/abs/runs/x"), "swarm-runs/x");
}

TEST(Ssh, FilesForAHostCarryOnlyItsRobotsCredentials) {
  EXPECT_EQ(files_for({3}, false), (std::vector<std::string>{"scenario.yaml", "dds/distributed.json", "dds/secret"}));
  const auto f = files_for({3, 4}, true);
  auto has = [&](const std::string& p) { return std::find(f.begin(), f.end(), p) != f.end(); };
  EXPECT_TRUE(has("security/ca.cert.pem"));
  EXPECT_TRUE(has("security/governance.p7s"));
  EXPECT_TRUE(has("security/launcher.key.pem"));
  EXPECT_TRUE(has("security/robot-3.key.pem"));
  EXPECT_TRUE(has("security/robot-4.perm.p7s"));
  EXPECT_FALSE(has("security/robot-5.key.pem"));
  EXPECT_FALSE(has("security/world.key.pem"));
  EXPECT_EQ(f.size(), 3u + 5u + 6u);
}

TEST(Ssh, ClockOffsetFromARoundTrip) {
  const Offset o = clock_offset(100.0, 105.1, 100.2);
  EXPECT_NEAR(o.offset, 5.0, 1e-9);
  EXPECT_NEAR(o.error, 0.1, 1e-9);
  EXPECT_EQ(last_line("a\nb\r\n\n  \n"), "b");
  EXPECT_EQ(last_line(""), "");
}
