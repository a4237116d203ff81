// The run's secret and the HMAC tags that vouch for its writers (common/vouch.hpp,
// wire::mark / hello_mark in idl/dds/dds.hpp): pure, no DDS entity is made.
#include <gtest/gtest.h>

#include <cstring>

#include "common/vouch.hpp"
#include "dds/dds.hpp"

namespace swarm {
namespace {

TEST(Vouch, TagIsHmacSha256InHex) {
  // RFC 4231, test case 2.
  EXPECT_EQ(vouch::tag("Jefe", {"what do ya want for nothing?"}),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  EXPECT_EQ(vouch::tag("k", {"a", "b"}), vouch::tag("k", {"a\nb"})) << "fields joined with a newline";
  EXPECT_NE(vouch::tag("k", {"a", "b"}), vouch::tag("K", {"a", "b"}));
}

TEST(Vouch, SecretsAreFreshAnd64HexDigits) {
  const std::string a = vouch::new_secret(), b = vouch::new_secret();
  EXPECT_EQ(a.size(), 64u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, b);
  EXPECT_TRUE(vouch::same(a, a));
  EXPECT_FALSE(vouch::same(a, b));
  EXPECT_FALSE(vouch::same(a, a.substr(1)));
}

/// The USER_DATA a writer of `participant` would carry (what wire::mark computes from its entity).
std::string mark_for(const wire::RunKey& k, const char* role, const unsigned char* participant) {
  return std::string(role) + " " + k.id + " " + vouch::tag(k.secret, {role, k.id, wire::guid_prefix_hex(participant)});
}

TEST(Vouch, AMarkHoldsOnlyForItsRoleRunAndParticipant) {
  const wire::RunKey key{"0123abcd", vouch::new_secret()};
  unsigned char world[16] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 0, 0, 1, 0xc1};
  unsigned char rogue[16];
  std::memcpy(rogue, world, sizeof rogue);
  rogue[11] ^= 1;
  const std::string m = mark_for(key, wire::kWorldRole, world);
  EXPECT_TRUE(wire::mark_holds(key, wire::kWorldRole, m, world));
  EXPECT_FALSE(wire::mark_holds(key, wire::kWorldRole, m, rogue)) << "copied to another participant";
  EXPECT_FALSE(wire::mark_holds(key, wire::kFaultRole, m, world)) << "another role";
  EXPECT_FALSE(wire::mark_holds(key, wire::kWorldRole, "swarm-world 0123abcd", world)) << "the run id alone";
  EXPECT_FALSE(wire::mark_holds(wire::RunKey{key.id, vouch::new_secret()}, wire::kWorldRole, m, world)) << "another run";
  // Without a secret (processes started by hand, or by an older launcher) the run id is the mark; without an id, none.
  EXPECT_TRUE(wire::mark_holds(wire::RunKey{key.id, ""}, wire::kWorldRole, "swarm-world 0123abcd", world));
  EXPECT_TRUE(wire::mark_holds(wire::RunKey{}, wire::kWorldRole, "", rogue));
}

TEST(Vouch, AHelloHoldsOnlyForItsRobotPidAndParticipant) {
  const wire::RunKey key{"0123abcd", vouch::new_secret()};
  unsigned char agent[16] = {9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 0, 0, 1, 0xc1};
  const std::string h = "swarm-agent " + vouch::tag(key.secret, {"hello", key.id, "3", "4242", wire::guid_prefix_hex(agent)});
  EXPECT_TRUE(wire::hello_mark_holds(key, 3, 4242, h, agent));
  EXPECT_FALSE(wire::hello_mark_holds(key, 4, 4242, h, agent)) << "another robot";
  EXPECT_FALSE(wire::hello_mark_holds(key, 3, 1, h, agent)) << "another pid";
  unsigned char rogue[16] = {8, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 0, 0, 1, 0xc1};
  EXPECT_FALSE(wire::hello_mark_holds(key, 3, 4242, h, rogue)) << "copied to another participant";
  EXPECT_FALSE(wire::hello_mark_holds(key, 3, 4242, "", agent)) << "no USER_DATA";
  EXPECT_TRUE(wire::hello_mark_holds(wire::RunKey{key.id, ""}, 3, 4242, "", agent)) << "no secret: not checked";
}

}  // namespace
}  // namespace swarm
