// swarm run --slurm's pure part: Slurm's node lists, the hosts made of them,
// the robots' split over the nodes, the srun command line.
#include <gtest/gtest.h>

#include <algorithm>

#include "placement/slurm_nodes.hpp"

namespace p = swarm::placement;
namespace hosts = swarm::launcher::hosts;

TEST(SlurmNodes, ExpandsCompressedLists) {
  EXPECT_EQ(p::expand_nodelist("node1"), (std::vector<std::string>{"node1"}));
  EXPECT_EQ(p::expand_nodelist("node[1-3]"), (std::vector<std::string>{"node1", "node2", "node3"}));
  EXPECT_EQ(p::expand_nodelist("n[08-10],gpu01"), (std::vector<std::string>{"n08", "n09", "n10", "gpu01"}));
  EXPECT_EQ(p::expand_nodelist("a[1,3-4]"), (std::vector<std::string>{"a1", "a3", "a4"}));
  EXPECT_EQ(p::expand_nodelist("r[1-2]n[1-2]"), (std::vector<std::string>{"r1n1", "r1n2", "r2n1", "r2n2"}));
}

TEST(SlurmNodes, BadListsAreOneLineNamingTheList) {
  for (const char* bad : {"", "node[1-", "node]1[", "node[3-1]", "node[a-b]", "a,,b"}) {
    try {
      p::expand_nodelist(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const p::NodeListError& e) {
      EXPECT_NE(std::string(e.what()).find("SLURM_JOB_NODELIST"), std::string::npos);
    }
  }
}

TEST(SlurmNodes, HostsSplitTheRobotsAsAHostsFileWithEqualWeights) {
  const auto hs = p::slurm_hosts({"node1", "node2", "node3"}, {"10.0.0.1", "10.0.0.2", "10.0.0.3"}, "42", "/opt/swarm");
  ASSERT_EQ(hs.size(), 3u);
  EXPECT_EQ(hs[1].address, "10.0.0.2");
  EXPECT_EQ(hs[1].swarm, "/opt/swarm");
  EXPECT_NE(hs[0].dir, hs[1].dir);  // nodes sharing /tmp keep their copies apart
  EXPECT_NE(hs[0].dir.find("42"), std::string::npos);
  hosts::HostsFile f;
  f.world_agents = 0;
  f.hosts = hs;
  const auto split = hosts::split_ids(f, 10);
  EXPECT_TRUE(split.world_ids.empty());
  ASSERT_EQ(split.host_ids.size(), 3u);
  EXPECT_EQ(split.host_ids[0], (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(split.host_ids[1], (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(split.host_ids[2], (std::vector<int>{7, 8, 9}));
}

TEST(SlurmNodes, SrunRunsOneTaskOnTheNodeInsideTheJob) {
  const auto a = p::srun_argv("42", "node2", "echo hi");
  EXPECT_EQ(a.front(), "srun");
  EXPECT_NE(std::find(a.begin(), a.end(), "--jobid=42"), a.end());
  EXPECT_NE(std::find(a.begin(), a.end(), "--nodelist=node2"), a.end());
  EXPECT_NE(std::find(a.begin(), a.end(), "--overlap"), a.end());
  EXPECT_EQ(a.back(), "echo hi");
  EXPECT_EQ(a[a.size() - 3], "sh");
}
