// deploy/EVOLVE.yaml, the shipped example for swarm evolve, is a valid configuration.
#include <gtest/gtest.h>

#include "evolve/evolve.hpp"

namespace swarm::evolve {
namespace {

TEST(EvolveExample, ShippedFileLoads) {
  const Config c = load_config(SWARM_DEPLOY_DIR "/EVOLVE.yaml");
  EXPECT_NE(c.base.find("evolution.yaml"), std::string::npos) << c.base;
  EXPECT_EQ(c.population, 20);
  EXPECT_EQ(c.elite, 6);
  EXPECT_EQ(c.generations, 10);
  EXPECT_EQ(c.steps_per_run, 50000);
  ASSERT_EQ(c.set.size(), 1u);
  EXPECT_EQ(c.set[0], "sample_interval=5000");
}

}  // namespace
}  // namespace swarm::evolve
