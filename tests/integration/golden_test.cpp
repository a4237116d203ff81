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

// Pinned on commit c6d8394 (2026-12-15), Debian 12, GCC 12, Box2D 2.4.1, x86_64.
const Golden kGolden[] = {
    {"default", "d7b9a53d4bed8b470efb8a6ed5344a3c6297f7f3ea6aef3d3252e7a0e5991c5b",
     "384abccb788855a5349f54f837b8b922e445a2ea0c95b41a8a7a210787b3b70f"},
    {"basic", "1832a4403da7c7a130a706eee1bc0c216c597f2b503d90d0eaf48de606c0a6e9",
     "f70e0fa250e1ab0ecae5914a7a4ac3d0fb6a1982c2407bb3fa72558f61908a7b"},
    {"alpha", "dea80d68cef09fac7b75774f8ed781e9e9e50ac39939235792c57cefc4bba4e6",
     "70b6d8b51ffacc141b26d3fa057e1cbf3f75a61702c391fb8151d943079d5840"},
    {"localisation", "aa2595f66f67e95b38119eb6bc145590ee5495a6b710d8c878befe0f1305507d",
     "17534c06da14e75cde4497f12ae3a3a58ff67db94fd40d7c4b2f55b4d0477877"},
    {"taxis", "915eb9b27e57ad9b4915550b51d1c31774469e11c2ab002dc5088a4c9860f0c6",
     "6f31976cff091fd2dac86e58f70142e9a36f5f2a0a120ac6bdf98f3a0e771803"},
    {"taxis_gaps", "4106bbd8f9f19547d64ff1fa4fc96908fa322eed5743ebbe87ba2840cb3f0134",
     "4cfdbc9bba5c3738b054bca6facdfa9fd002b7d23a6b1c5de4a0479400d1108a"},
    {"concentric", "e05134af956433c3a8f8a96a877fe098d04bdf0df3cd20a0cc3f06a6c5cb7069",
     "a7934fe066287627b884c63026a7c292321855ad230b8955ec266264c17ca8db"},
    {"radial_a", "7d3dfd63e74d45ba889578f8c2bd11a0d3f9b46b62562c92da64cfcb00b6ea14",
     "e6827c56ddbabf563f2facf609d8788921c7a364341cde019adfaed9d8476efd"},
    {"radial_b", "626e99e3bcdfae44bf6ff3fc2cc57514d3755e79561145d9692e413ee293d6cd",
     "7e4ea447633b592ca66171e6d644822deacb870164109e4d86514685440e5ad4"},
    {"axis", "1b5e5a3e98d6c2c911a80505376f01e47703e36fbec978314a1a5cc06100ac73",
     "cf3eff2df39efa2bb031674b8b1f13dd555c1452d0231fad981a6552c1aa4988"},
    {"evolution", "14e3a13e50668bf5667b8d2c7802ef2aeacca8befafc7bdb7651bbafac46e720",
     "6d5e571c61b3d788e34da46c0491aaac32a19e9679734af03cc09f1e7573f5ce"},
    {"faults", "522755324ad8a56098e24bdfce7c89281d6b79c3bf8f28495dc56901797a61d6",
     "78e65eb935beb50679fe89f4a4069d4fd09a351224c5b222e0a3925f59c05c12"},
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
