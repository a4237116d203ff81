// summary.json's provenance keys (idl/common/common/provenance.hpp).
#include "common/provenance.hpp"

#include <gtest/gtest.h>

#include <regex>

namespace swarm::provenance {
namespace {

TEST(Provenance, Iso8601IsUtcWithWholeSeconds) {
  EXPECT_EQ(iso8601_utc(std::chrono::system_clock::time_point{}), "1970-01-01T00:00:00Z");
  // 2026-12-15 15:25:03 UTC, plus 0.7 s that are dropped.
  const auto t = std::chrono::system_clock::time_point{std::chrono::seconds{1797348303}} + std::chrono::milliseconds{700};
  EXPECT_EQ(iso8601_utc(t), "2026-12-15T15:25:03Z");
}

TEST(Provenance, CmdlineSplitsOnNul) {
  using namespace std::string_literals;
  EXPECT_EQ(split_cmdline("swarm\0run\0--set\0beta=5\0"s), (std::vector<std::string>{"swarm", "run", "--set", "beta=5"}));
  EXPECT_EQ(split_cmdline("a\0\0b"s), (std::vector<std::string>{"a", "", "b"}));  // an empty argument stays
  EXPECT_TRUE(split_cmdline("").empty());
}

TEST(Provenance, ThisProcess) {
  const auto argv = command();
  ASSERT_FALSE(argv.empty());
  EXPECT_NE(argv[0].find("provenance_test"), std::string::npos);
  EXPECT_TRUE(std::regex_match(started_at(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) << started_at();
  EXPECT_FALSE(host().empty());
  EXPECT_STREQ(version(), SWARM_PROJECT_VERSION);
  const std::string c = commit();
  EXPECT_TRUE(c == "unknown" || std::regex_match(c, std::regex("[0-9a-f]{4,40}"))) << c;
  EXPECT_EQ(version_line("swarm"), std::string("swarm ") + SWARM_PROJECT_VERSION + " (commit " + c + ")");
}

TEST(Provenance, StampAddsTheKeysAndKeepsWhatIsThere) {
  nlohmann::json j = {{"robots", 20}, {"host", "10.0.0.1"}};
  stamp(j);
  EXPECT_EQ(j["host"], "10.0.0.1");  // a distributed run's address stays
  EXPECT_EQ(j["version"], version());
  EXPECT_EQ(j["commit"], commit());
  EXPECT_EQ(j["command"], command());
  EXPECT_EQ(j["started_at"], started_at());
  nlohmann::json k = nlohmann::json::object();
  stamp(k);
  EXPECT_EQ(k["host"], host());
}

}  // namespace
}  // namespace swarm::provenance
