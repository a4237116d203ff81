// swarm view's Host check (deploy/view/host_check.hpp): a DNS-rebound page names its own site in Host.
#include <gtest/gtest.h>

#include "view/host_check.hpp"
#include "view/shown_paths.hpp"

namespace swarm::view {
namespace {

TEST(ViewHost, OnlyAnAddressAndTheViewsOwnPortAreAnswered) {
  EXPECT_TRUE(host_allowed("127.0.0.1:8080", 8080));
  EXPECT_TRUE(host_allowed("localhost:8080", 8080));
  EXPECT_TRUE(host_allowed("LocalHost:8080", 8080));
  EXPECT_TRUE(host_allowed("10.0.0.5:8080", 8080)) << "a view bound to another address, reached by it";
  EXPECT_TRUE(host_allowed("[::1]:8080", 8080));
  EXPECT_TRUE(host_allowed("127.0.0.1", 80));
  EXPECT_FALSE(host_allowed("evil.example:8080", 8080)) << "DNS rebinding";
  EXPECT_FALSE(host_allowed("127.0.0.1.evil.example:8080", 8080));
  EXPECT_FALSE(host_allowed("localhost.:8080", 8080));
  EXPECT_FALSE(host_allowed("127.0.0.1:8081", 8080)) << "another port";
  EXPECT_FALSE(host_allowed("127.0.0.1", 8080)) << "no port: 80";
  EXPECT_FALSE(host_allowed("", 8080)) << "no Host at all";
  EXPECT_FALSE(host_allowed("127.0.0.1:", 8080));
  EXPECT_FALSE(host_allowed("127.0.0.1:8080x", 8080));
  EXPECT_FALSE(host_allowed("[::1", 8080));
  EXPECT_FALSE(host_allowed("[evil]:8080", 8080));
  EXPECT_FALSE(host_allowed("[::1]x:8080", 8080));
}

TEST(ViewPaths, RunFoldersByTheirRelativeNamesOnly) {
  EXPECT_EQ(shown_dir("runs/beta5"), "runs/beta5");
  EXPECT_EQ(shown_dir("runs/beta5/"), "runs/beta5");
  EXPECT_EQ(shown_dir("/home/someone/runs/beta5"), "beta5");
  EXPECT_EQ(shown_dir("/home/someone/runs/beta5/"), "beta5");
  EXPECT_EQ(shown_dir("../../home/someone/runs/beta5"), "beta5") << "a climb out names the tree above";
  EXPECT_NE(shown_dir("."), ".");
  EXPECT_EQ(shown_dir(".").find('/'), std::string::npos);
}

TEST(ViewPaths, TextOfTheRecordLosesEveryAbsolutePath) {
  const std::vector<std::string> spellings = {"/home/someone/runs/beta5", "runs/beta5"};
  EXPECT_EQ(without_paths("world_server exited with code 3 (see /home/someone/runs/beta5/logs/world.log)", spellings, "runs/beta5"),
            "world_server exited with code 3 (see runs/beta5/logs/world.log)");
  EXPECT_EQ(without_paths("robot program said: /opt/lab/bin/keeper: cannot open /etc/keeper.conf", spellings, "runs/beta5"),
            "robot program said: keeper: cannot open keeper.conf");
  EXPECT_EQ(without_paths("'/srv/x/y.yaml', and (/a/b)", spellings, "b5"), "'y.yaml', and (b)");
  EXPECT_EQ(without_paths("/home/someone/runs/beta55/x", spellings, "b5"), "x") << "another folder whose name starts alike";
  // What is no path stays: ratios, a lone slash, ids.
  EXPECT_EQ(without_paths("p=0.5/2, 1 / 3, pid=12 host=vm", spellings, "b5"), "p=0.5/2, 1 / 3, pid=12 host=vm");
  EXPECT_EQ(without_paths("", spellings, "b5"), "");
}

}  // namespace
}  // namespace swarm::view
