// Unit tests of the pieces that spread a run over hosts: id specs, the
// distributed Cyclone configuration, distributed.json and the agent fleet.
#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <sys/socket.h>
#include <netinet/in.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "launcher/agents.hpp"
#include "launcher/cyclone_config.hpp"
#include "launcher/fleet.hpp"
#include "launcher/ids.hpp"

namespace fs = std::filesystem;
using namespace swarm::launcher;

namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("swarm-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

DistributedInfo info() {
  DistributedInfo i;
  i.world = "10.77.0.1";
  i.domain = 40;
  i.shards = 3;
  i.shard_size = 4;
  i.lease_s = 1.0;
  i.robots = 10;
  i.local_ids = {0, 1};
  return i;
}

}  // namespace

// --- id specs

TEST(agentsIdSpec, ListsAndRanges) {
  EXPECT_EQ(parse_id_spec("0-9,12,20-22", 30), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 20, 21, 22}));
  EXPECT_EQ(parse_id_spec("7", 8), (std::vector<int>{7}));
  EXPECT_EQ(parse_id_spec("5,1-2", 8), (std::vector<int>{1, 2, 5}));
  EXPECT_EQ(parse_id_spec("3-3", 8), (std::vector<int>{3}));
  EXPECT_TRUE(parse_id_spec("", 8).empty());
}

TEST(agentsIdSpec, RejectsBadSpecs) {
  for (const char* bad : {"5-2", "0-10", "10", "-1", "a", "1,,2", "1-", "-", "1-2-3", " 1", "1,", "2,2", "0-3,3"}) {
    EXPECT_THROW(parse_id_spec(bad, 10), IdSpecError) << bad;
  }
}

TEST(agentsIdSpec, MessagesNameThePart) {
  try {
    parse_id_spec("0-3,5-2", 10);
    FAIL();
  } catch (const IdSpecError& e) {
    EXPECT_NE(std::string(e.what()).find("'5-2'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("reversed"), std::string::npos) << e.what();
  }
  try {
    parse_id_spec("8-12", 10);
    FAIL();
  } catch (const IdSpecError& e) {
    EXPECT_NE(std::string(e.what()).find("0-9"), std::string::npos) << e.what();
  }
}

TEST(agentsIdSpec, FormatIsShortestAndRoundTrips) {
  EXPECT_EQ(format_id_spec({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
  EXPECT_EQ(format_id_spec({}), "");
  EXPECT_EQ(format_id_spec({4}), "4");
  const auto ids = parse_id_spec("0-9,12,20-29", 30);
  EXPECT_EQ(format_id_spec(ids), "0-9,12,20-29");
}

// --- the distributed Cyclone configuration

TEST(cycloneDistributed, AgentBindsItsHostAndPeersOnlyTheWorld) {
  const DdsLayout l = distributed_layout(info(), "10.77.0.3");
  for (int k = 0; k < 3; ++k) {
    const std::string xml = cyclone_xml(l, Role::kAgent, k);
    EXPECT_EQ(count(xml, "<NetworkInterface address=\"10.77.0.3\"/>"), 1) << xml;
    EXPECT_EQ(count(xml, "<AllowMulticast>false</AllowMulticast>"), 1);
    EXPECT_EQ(count(xml, "<ParticipantIndex>none</ParticipantIndex>"), 1);
    EXPECT_EQ(count(xml, "<Peer "), 1) << xml;
    EXPECT_EQ(count(xml, "<Peer address=\"10.77.0.1:" + std::to_string(discovery_port(40 + k, 0)) + "\"/>"), 1) << xml;
    EXPECT_EQ(count(xml, "127.0.0.1"), 0);
    EXPECT_EQ(count(xml, "<Domain id=\"any\">"), 1);
  }
}

TEST(cycloneDistributed, WorldAndMonitorBindTheWorldAddress) {
  const DdsLayout l = distributed_layout(info(), "10.77.0.1");
  const std::string world = cyclone_xml(l, Role::kWorld);
  // One domain per shard, each on the world's address, multicast off, index 0.
  EXPECT_EQ(count(world, "<Domain id="), 3);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(count(world, "<Domain id=\"" + std::to_string(40 + k) + "\">"), 1);
  EXPECT_EQ(count(world, "<NetworkInterface address=\"10.77.0.1\"/>"), 3);
  EXPECT_EQ(count(world, "<AllowMulticast>false</AllowMulticast>"), 3);
  EXPECT_EQ(count(world, "<ParticipantIndex>0</ParticipantIndex>"), 3);
  // The world peers with no one: the monitor and the agents find it (and so send the handshake requests).
  EXPECT_EQ(count(world, "<Peer "), 0);
  EXPECT_EQ(count(world, "127.0.0.1"), 0);
  const std::string monitor = cyclone_xml(l, Role::kMonitor);
  EXPECT_EQ(count(monitor, "<NetworkInterface address=\"10.77.0.1\"/>"), 1);
  EXPECT_EQ(count(monitor, "<Peer address=\"10.77.0.1:" + std::to_string(discovery_port(40, 0)) + "\"/>"), 1);
  EXPECT_EQ(count(monitor, "<ParticipantIndex>1</ParticipantIndex>"), 1);
  EXPECT_EQ(count(monitor, "<AllowMulticast>false</AllowMulticast>"), 1);
}

TEST(cycloneDistributed, LocalDefaultsStayOnLoopback) {
  const std::string xml = cyclone_xml(DdsLayout{}, Role::kAgent, 0);
  EXPECT_EQ(count(xml, "<NetworkInterface address=\"127.0.0.1\"/>"), 1);
}

// --- distributed.json

TEST(cycloneDomain, HeldDomainsAreNotPickedTwice) {
  // Two launchers starting at once: the second must not take the first's domains.
  std::vector<int> first, second;
  const int a = pick_free_domain(97, 2, first);
  const int b = pick_free_domain(97, 1, second);
  EXPECT_EQ(first.size(), 2u);
  EXPECT_NE(b, a);
  EXPECT_NE(b, a + 1);
  for (int fd : first) close(fd);
  for (int fd : second) close(fd);
  std::vector<int> again;
  EXPECT_EQ(pick_free_domain(97, 2, again), a) << "released with the launcher";
  for (int fd : again) close(fd);
}

TEST(cycloneDomain, FixedPortsStayBelowTheEphemeralRange) {
  // Another process's port-0 socket can take any port of the ephemeral range.
  EXPECT_EQ(highest_safe_domain(32768), 101);
  EXPECT_LT(discovery_port(101, 1) + 1, 32768);
  EXPECT_GE(discovery_port(102, 0), 32768);
  EXPECT_EQ(highest_safe_domain(7000), 0);
  EXPECT_EQ(highest_safe_domain(65536), 230);
  const int low = first_ephemeral_port();
  for (int hint : {0, 57, 99, 150, 199}) {
    std::vector<int> fds;
    const int d = pick_free_domain(hint, 3, fds);
    EXPECT_LT(discovery_port(d + 2, 1) + 1, low) << "hint " << hint << " domain " << d;
    for (int fd : fds) close(fd);
  }
}

TEST(cycloneDomain, ABoundPortIsSeenWithoutBindingIt) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ASSERT_EQ(getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
  const int port = ntohs(a.sin_port);
  EXPECT_TRUE(udp_port_bound(port));
  close(fd);
  EXPECT_FALSE(udp_port_bound(port));
}

TEST(agentsDistributedJson, RoundTrips) {
  const fs::path dir = fresh("djson");
  {
    std::ofstream out(dir / "distributed.json");
    out << to_json_text(info());
  }
  const DistributedInfo back = read_distributed((dir / "distributed.json").string());
  EXPECT_EQ(back.world, "10.77.0.1");
  EXPECT_EQ(back.domain, 40);
  EXPECT_EQ(back.shards, 3);
  EXPECT_EQ(back.shard_size, 4);
  EXPECT_DOUBLE_EQ(back.lease_s, 1.0);
  EXPECT_EQ(back.robots, 10);
  EXPECT_EQ(back.local_ids, (std::vector<int>{0, 1}));
  fs::remove_all(dir);
}

TEST(agentsDistributedJson, ErrorsNameFileAndKey) {
  const fs::path dir = fresh("djson-bad");
  const std::string path = (dir / "distributed.json").string();
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    {
      std::ofstream out(path);
      out << text;
    }
    try {
      read_distributed(path);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"world":"10.0.0.1","shards":1,"shard_size":128,"lease_s":1,"robots":8})", "key 'domain'");
  expect_error(R"({"world":"nowhere","domain":3,"shards":1,"shard_size":128,"lease_s":1,"robots":8})", "key 'world'");
  expect_error(R"({"world":"10.0.0.1","domain":"x","shards":1,"shard_size":128,"lease_s":1,"robots":8})", "key 'domain'");
  expect_error(R"({"world":"10.0.0.1","domain":3,"shards":2,"shard_size":128,"lease_s":1,"robots":8})", "key 'shards'");
  expect_error("not json", "not valid JSON");
  fs::remove_all(dir);
  EXPECT_THROW(read_distributed(path), InputError);
}

TEST(agentsAddress, Ipv4AndRoute) {
  EXPECT_TRUE(is_ipv4("10.77.0.1"));
  EXPECT_FALSE(is_ipv4("10.77.0"));
  EXPECT_FALSE(is_ipv4("host.example"));
  EXPECT_EQ(local_address_towards("127.0.0.1"), "127.0.0.1");
  EXPECT_EQ(local_address_towards("bad"), "");
}

// --- the agent fleet: a stand-in robot_agent records its command line and environment

TEST(fleetAgents, StartsEachRobotOnItsShardAndRestarts) {
  const fs::path dir = fresh("fleet");
  {
    std::ofstream script(dir / "robot_agent");
    script << "#!/bin/sh\n"
              "while [ $# -gt 0 ]; do [ \"$1\" = --id ] && id=$2; shift; done\n"
              "echo \"$CYCLONEDDS_URI\" >> " << (dir / "out-").string() << "$id\n";
  }
  fs::permissions(dir / "robot_agent", fs::perms::owner_all);
  swarm::process::Children kids;
  FleetConfig c;
  c.bin_dir = dir.string();
  c.scenario = (dir / "scenario.yaml").string();
  c.domain = 20;
  c.shard_size = 2;
  c.lease_s = 1.5;
  c.shard_configs = {"/cfg/a0.xml", "/cfg/a1.xml"};
  c.log = (dir / "agents.log").string();
  AgentFleet fleet(kids, c);
  EXPECT_EQ(fleet.argv(3), (std::vector<std::string>{dir.string() + "/robot_agent", "--scenario", c.scenario, "--id",
                                                     "3", "--domain", "21", "--lease", std::to_string(1.5)}));
  const pid_t p0 = fleet.start(0);
  const pid_t p3 = fleet.start(3);
  EXPECT_EQ(fleet.pid_of(0), p0);
  EXPECT_EQ(fleet.pid_of(3), p3);
  EXPECT_EQ(fleet.pid_of(1), 0);
  EXPECT_EQ(fleet.robot_of(p3), 3);
  EXPECT_FALSE(fleet.robot_of(12345678).has_value());
  EXPECT_THROW(fleet.start(4), std::runtime_error);  // no shard 2 configured
  kids.wait_for({p0, p3}, 10.0);
  // A restart is start() again: a new PID for the same robot; the old one still names it.
  const pid_t p3b = fleet.start(3);
  EXPECT_NE(p3b, p3);
  EXPECT_EQ(fleet.pid_of(3), p3b);
  EXPECT_EQ(fleet.robot_of(p3b), 3);
  EXPECT_EQ(fleet.robot_of(p3), 3);
  EXPECT_EQ(fleet.pids().size(), 2u);
  kids.wait_for({p3b}, 10.0);
  EXPECT_EQ(slurp(dir / "out-0"), "file:///cfg/a0.xml\n");
  EXPECT_EQ(slurp(dir / "out-3"), "file:///cfg/a1.xml\nfile:///cfg/a1.xml\n");
  fs::remove_all(dir);
}

// An agent stopped during its start-up must still exit 0: the fleet starts it
// with SIGTERM blocked (robot_agent unblocks it once its handler is there).
TEST(fleetAgents, StartsAgentsWithSigtermBlocked) {
  const fs::path dir = fresh("fleet-mask");
  {
    std::ofstream script(dir / "robot_agent");
    script << "#!/bin/sh\ngrep '^SigBlk:' /proc/$$/status | cut -f2 > " << (dir / "mask").string() << "\n";
  }
  fs::permissions(dir / "robot_agent", fs::perms::owner_all);
  swarm::process::Children kids;
  FleetConfig c;
  c.bin_dir = dir.string();
  c.scenario = (dir / "scenario.yaml").string();
  c.shard_configs = {"/cfg/a0.xml"};
  c.log = (dir / "agents.log").string();
  AgentFleet fleet(kids, c);
  const pid_t p = fleet.start(0);
  const auto exits = kids.wait_for({p}, 30.0);
  ASSERT_EQ(exits.size(), 1u);
  EXPECT_EQ(exits[0].code, 0);
  const unsigned long long mask = std::stoull(slurp(dir / "mask"), nullptr, 16);
  EXPECT_NE(mask & (1ULL << (SIGTERM - 1)), 0u) << std::hex << mask;
  // Other children (the world, the monitor) are not held.
  const pid_t q = kids.spawn({(dir / "robot_agent").string()}, {}, c.log);
  kids.wait_for({q}, 30.0);
  EXPECT_EQ(std::stoull(slurp(dir / "mask"), nullptr, 16) & (1ULL << (SIGTERM - 1)), 0u);
  fs::remove_all(dir);
}

