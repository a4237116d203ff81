// common/progress.hpp: the rate over the last seconds, the ETA, when a plain line is due.
#include "common/progress.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace swarm::progress {
namespace {

TEST(Duration, SecondsMinutesHoursAndUnknown) {
  EXPECT_EQ(duration_text(42.4), "42 s");
  EXPECT_EQ(duration_text(600), "10 min");
  EXPECT_EQ(duration_text(3 * 3600), "3.0 h");
  EXPECT_EQ(duration_text(-1), "?");
  EXPECT_EQ(duration_text(std::numeric_limits<double>::quiet_NaN()), "?");
  EXPECT_EQ(duration_text(std::numeric_limits<double>::infinity()), "?");
}

TEST(RateMeter, NoRateUntilHalfASecondOfReadings) {
  RateMeter m;
  EXPECT_FALSE(m.per_s());
  m.add(1.0, 100);
  EXPECT_FALSE(m.per_s());
  m.add(1.2, 300);
  EXPECT_FALSE(m.per_s());
  EXPECT_FALSE(m.eta_s(1000));
  m.add(1.5, 600);
  ASSERT_TRUE(m.per_s());
  EXPECT_DOUBLE_EQ(*m.per_s(), 1000.0);
  ASSERT_TRUE(m.eta_s(10600));
  EXPECT_DOUBLE_EQ(*m.eta_s(10600), 10.0);
}

TEST(RateMeter, TheRateIsOverTheLastWindowOnly) {
  RateMeter m(10.0);
  // A slow start (10 steps/s for 20 s), then 1,000 steps/s.
  double done = 0;
  for (int t = 0; t <= 20; ++t) m.add(t, done += 10);
  for (int t = 21; t <= 40; ++t) m.add(t, done += 1000);
  ASSERT_TRUE(m.per_s());
  EXPECT_DOUBLE_EQ(*m.per_s(), 1000.0);
}

TEST(RateMeter, NoEtaWithoutProgress) {
  RateMeter m;
  m.add(0, 50);
  m.add(5, 50);
  EXPECT_DOUBLE_EQ(*m.per_s(), 0.0);
  EXPECT_FALSE(m.eta_s(100));
}

TEST(Every, FirstCallThenEachInterval) {
  Every e(5.0);
  EXPECT_TRUE(e.due(0.3));
  EXPECT_FALSE(e.due(1.0));
  EXPECT_FALSE(e.due(5.2));
  EXPECT_TRUE(e.due(5.3));
  EXPECT_FALSE(e.due(10.0));
  EXPECT_TRUE(e.due(11.0));
}

}  // namespace
}  // namespace swarm::progress
