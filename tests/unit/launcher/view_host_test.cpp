// swarm view's Host check (deploy/view/host_check.hpp): a DNS-rebound page names its own site in Host.
#include <gtest/gtest.h>

#include "view/host_check.hpp"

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

}  // namespace
}  // namespace swarm::view
