// Pinned behaviour (as Box2D's determinism test pins its own): every shipped
// scenario, run in lockstep at seed 3 for 20,000 steps, must give these
// SHA-256 digests of metrics.csv and poses.csv. A change of behaviour updates
// the digests in the same commit, with the reason in its message; a change
// that was meant to keep behaviour and moves a digest is a bug.
//
// To print the digests of the current build:
//   SWARM_GOLDEN_PRINT=1 build/bin/golden_integration_test
#include <gtest/gtest.h>
#include <openssl/evp.h>

#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <string>

#include "harness.hpp"

namespace swarm::test {
namespace {

std::string sha256_of(const std::string& path) {
  const std::string data = read_file(path);
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(data.data(), data.size(), md, &len, EVP_sha256(), nullptr);
  std::ostringstream hex;
  for (unsigned int i = 0; i < len; ++i) hex << std::hex << std::setw(2) << std::setfill('0') << int{md[i]};
  return hex.str();
}

struct Golden {
  const char* scenario;  ///< deploy/scenarios/<scenario>.yaml
  const char* metrics;   ///< SHA-256 of metrics.csv
  const char* poses;     ///< SHA-256 of poses.csv
};

// Pinned on branch h21 (2026-12-18), Debian 12, GCC 12, Box2D 2.4.1, x86_64: metrics.csv with the
// delivered graph's two columns and area_packed (was area_lower), poses.csv every pose_interval
// (100) steps with delivered_component. Without those columns and rows the files are those of the
// digests pinned on commit c6d8394 (2026-12-15), byte for byte.
const Golden kGolden[] = {
    {"default", "90486ba4189e20984f9c599b3cc3c7baa9e7571517cb9e3b6d00c836b49dba38",
     "ea282f94d5bf9375c0f5bb0e39f50d6946af09dc8cc0d696126feb56983c2cd8"},
    {"basic", "b6f3ad49ac908c46575a230d4b8fa840fdea23da44111f6e520eac20dd08a328",
     "50f96b3fd42254ddb75a655d2aa6ceed084bc965c266419be96c82233c3a89df"},
    {"alpha", "71cd0817f64fe224470bbe9f16a54e8a078607b1150e09a8474d0b0a948bf197",
     "0d9d4ce23209017a3555c3d123998df0573ee668173191905cc6c4a14784890d"},
    {"localisation", "25e4c067a32023ad0b39d5726d58a2be36a44b0f90f38db7a9974bac7034072d",
     "f979605697c627989682ec2c191da53d7589c0abcdbb10cdfdb76ef4d97a0436"},
    {"taxis", "febb53d06ec18a802a461ebf860f84346a976c0fecbffc4d0ef7e8477047b8d9",
     "84c9e305fcc40f6dd90856249774aa59d705f8c04756267f6310f947b8a6fe19"},
    {"taxis_gaps", "120b81004bb59696bf4d4c4782e4c43fd3f00e5f1a614aed7f400e372b101b12",
     "e5c4cf0861e159eb93f9ca67ab99c1138b4f1d49c28e0e92d2be62ceb73c2feb"},
    {"concentric", "2437968960a8bf68a83d52f63135b53c903699d8ba7a0dd0a73ef8f2afe4e5b7",
     "9ecd59886a222bc8a96e6a189f8b69f0888693d2744a1f281ee438c64a69d586"},
    {"radial_a", "7557b80b82af44f6dafb840eaae7f19e050d381ec06fa97fb2e7729ea4edd635",
     "f05b8f3069e8a53d2451ccc875d31d0751f6adb76d6615ab02c8a74a9712189c"},
    {"radial_b", "1f9b1141ce9a2048d206e5314a4ecd3181273ef5c3ec2ebf8a64d2567b0e447d",
     "6dc7b356c5b02c0ef01ff1443113ddd3f59a9b2d15f8c2c66eea88d8b8b86c5a"},
    {"axis", "c3feaf74d51983b63b280abef936870a316b85611bd76dfe4a3678296b5d41d2",
     "818157c7044187745f2d68a6d103989dbc8bd1dea30892db9cdd72b357f78fdc"},
    {"evolution", "4eebdd57e7e6526429f9a967717da65e9afe022bf5ad7bf8f5ee909e76404f6a",
     "0a0a3a9e60ffa29c2260edcbb0dbe3d17abdda3371ab4c89d06feab3859ff57a"},
    {"faults", "91f90215f03ec635e84deabbd0d0fa5ea8eb990258c17d57bc311472c59f5ead",
     "c3b2fd8532ad2dd2efe6aae8c9beb09eb637b733468a31dec253fda7c5dcf328"},
};

class GoldenTest : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenTest, RecordsMatchThePinnedDigests) {
  const Golden& g = GetParam();
  const std::string dir = fresh_dir(std::string("golden-") + g.scenario);
  const auto r = run_swarm({"run", std::string(SWARM_SCENARIOS_DIR) + "/" + g.scenario + ".yaml", "--steps", "20000",
                            "--seed", "3", "--out", dir, "--force", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string metrics = sha256_of(dir + "/metrics.csv");
  const std::string poses = sha256_of(dir + "/poses.csv");
  if (std::getenv("SWARM_GOLDEN_PRINT") != nullptr) {
    std::printf("    {\"%s\", \"%s\",\n     \"%s\"},\n", g.scenario, metrics.c_str(), poses.c_str());
  }
  EXPECT_EQ(metrics, g.metrics) << g.scenario << ": metrics.csv differs from the pinned behaviour";
  EXPECT_EQ(poses, g.poses) << g.scenario << ": poses.csv differs from the pinned behaviour";
}

INSTANTIATE_TEST_SUITE_P(Shipped, GoldenTest, ::testing::ValuesIn(kGolden),
                         [](const ::testing::TestParamInfo<Golden>& p) { return std::string(p.param.scenario); });

}  // namespace
}  // namespace swarm::test
