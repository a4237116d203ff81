// Unit tests of the world's readings of the thesis's noise (readings.message_loss,
// readings.actuator_noise, readings.sensor_noise): each non-default value draws
// what its key says, and the defaults keep the per-delivery, per-step draws.
#include "world_server/core/medium.hpp"
#include "world_server/core/world.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace swarm::world {
namespace {

using scenario::MessageLoss;
using test::drive;
using test::placed;

// ---------------------------------------------------------------- message loss

TEST(ReadingMessageLoss, PerBroadcastAllReceiversMissItTogether) {
  std::vector<Point> pts;
  for (int i = 0; i < 12; ++i) pts.emplace_back(3.0 * i, 1.0 * (i % 3));  // all within 40 of robot 0
  const std::vector<std::uint8_t> alive(pts.size(), 1);
  const SpatialGrid grid(pts, 40.0);
  std::mt19937_64 rng(5);
  const double loss = 0.3;
  int lost = 0, heard = 0;
  const int broadcasts = 4000;
  for (int b = 0; b < broadcasts; ++b) {
    const auto got = radio_receivers(grid, pts, alive, 0, 40.0, loss, rng, MessageLoss::kPerBroadcast);
    ASSERT_TRUE(got.empty() || got.size() == pts.size() - 1) << "all or none, got " << got.size();
    (got.empty() ? lost : heard) += 1;
  }
  const double share = static_cast<double>(lost) / broadcasts;
  EXPECT_NEAR(share, loss, 4.0 * std::sqrt(loss * (1 - loss) / broadcasts)) << "lost share " << share;
  EXPECT_GT(heard, 0);
}

TEST(ReadingMessageLoss, PerBroadcastDrawsOncePerBroadcastPerDeliveryOncePerReceiver) {
  const std::vector<Point> pts{{0, 0}, {1, 0}, {2, 0}, {3, 0}};
  const std::vector<std::uint8_t> alive(4, 1);
  const SpatialGrid grid(pts, 40.0);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    std::mt19937_64 rng(seed), ref(seed);
    const auto got = radio_receivers(grid, pts, alive, 0, 40.0, 0.5, rng, MessageLoss::kPerBroadcast);
    const bool lost = std::uniform_real_distribution<double>(0.0, 1.0)(ref) < 0.5;
    const std::vector<int> expected = lost ? std::vector<int>() : std::vector<int>({1, 2, 3});
    EXPECT_EQ(got, expected);
    EXPECT_TRUE(rng == ref) << "exactly one draw per broadcast";
  }
  // A dead sender reaches no one and draws nothing.
  std::mt19937_64 rng(1), ref(1);
  const std::vector<std::uint8_t> dead{0, 1, 1, 1};
  EXPECT_TRUE(radio_receivers(grid, pts, dead, 0, 40.0, 0.5, rng, MessageLoss::kPerBroadcast).empty());
  EXPECT_TRUE(rng == ref);
}

TEST(ReadingMessageLoss, PerBroadcastThroughTheWorldWithAndWithoutFaults) {
  for (bool with_fault : {false, true}) {
    auto s = placed({{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {-10, 0, 0}});
    s.noise.message_loss = 0.5;
    s.readings.message_loss = MessageLoss::kPerBroadcast;
    s.seed = 9;
    if (with_fault) {
      // A radio fault that changes nothing (a range of 1,000) routes broadcasts through the fault path.
      s = scenario::load_text(scenario::to_yaml(s), "t.yaml",
                              {"faults=[{at: 0, kind: range, range: 1000, duration: 100000}]"});
    }
    World w(s);
    int all = 0, none = 0;
    for (int k = 0; k < 400; ++k) {
      w.begin_step();
      for (int i : w.due()) {
        (void)w.take_frame(i);
        Command c = drive(i, w.step(), 0.0, 0.0, w.step() + 1, Motion::kStop);
        if (i == 0) c.broadcast = Payload{0, k, 0, {}, {}, 0};
        const auto reached = w.apply(c);
        if (i == 0) {
          ASSERT_TRUE(reached.empty() || reached.size() == 3u) << "with_fault " << with_fault;
          (reached.empty() ? none : all) += 1;
        }
      }
      w.advance();
    }
    EXPECT_GT(all, 120) << with_fault;
    EXPECT_GT(none, 120) << with_fault;
  }
}

// ---------------------------------------------------------------- actuator noise

/// Per-step forward displacements of one robot driven straight for `steps`.
std::vector<double> step_lengths(scenario::ActuatorNoise mode, int steps, int change_at) {
  auto s = placed({{0, 0, 0}});
  s.noise.actuator = 0.1;
  s.readings.actuator_noise = mode;
  World w(s);
  std::vector<double> out;
  double x = w.truth()[0].pose.position.x();
  for (int k = 0; k < steps; ++k) {
    if (!w.due().empty()) {
      (void)w.take_frame(0);
      const double v = k < change_at ? 0.01 : 0.02;  // a new manoeuvre at change_at
      w.apply(drive(0, w.step(), v, v, w.step() + 1));
    }
    w.advance();
    const double nx = w.truth()[0].pose.position.x();
    out.push_back(nx - x);
    x = nx;
  }
  return out;
}

TEST(ReadingActuatorNoise, PerManoeuvreOneErrorUntilTheWheelsChange) {
  const auto d = step_lengths(scenario::ActuatorNoise::kPerManoeuvre, 60, 30);
  for (int k = 1; k < 30; ++k) EXPECT_NEAR(d[k], d[0], 1e-6) << "step " << k;
  for (int k = 31; k < 60; ++k) EXPECT_NEAR(d[k], d[30], 1e-6) << "step " << k;
  EXPECT_LE(std::abs(d[0] / 0.01 - 1.0), 0.1 + 1e-4);
  EXPECT_LE(std::abs(d[30] / 0.02 - 1.0), 0.1 + 1e-4);
  EXPECT_GT(std::abs(d[30] / 0.02 - d[0] / 0.01), 1e-6) << "a fresh error for the new manoeuvre";
}

TEST(ReadingActuatorNoise, PerStepAFreshErrorEachStep) {
  const auto d = step_lengths(scenario::ActuatorNoise::kPerStep, 30, 30);
  int differ = 0;
  for (int k = 1; k < 30; ++k) differ += std::abs(d[k] - d[k - 1]) > 1e-6 ? 1 : 0;
  EXPECT_GT(differ, 25);
}

// ---------------------------------------------------------------- sensor noise

/// Share of steps with each sensor of robot 0 on, with robot 1 right in front (front sensors truly on).
struct Shares {
  double front = 0.0;  ///< truly on: front_left or front_right off
  double back = 0.0;   ///< truly off: back on
};
Shares sensor_shares(scenario::SensorNoise mode, double p) {
  // Robot 1 straight ahead at 5 units: bearing 0, in both front sectors' border (front_left [0, 90]).
  auto s = placed({{0, 0, 0}, {5, 0, 0}});
  s.noise.ir = p;
  s.readings.sensor_noise = mode;
  World w(s);
  const int steps = 20000;
  int front_off = 0, back_on = 0;
  for (int k = 0; k < steps; ++k) {
    w.advance();
    const Frame f = w.take_frame(0);
    front_off += f.ir.front_left ? 0 : 1;
    back_on += f.ir.back ? 1 : 0;
  }
  return {static_cast<double>(front_off) / steps, static_cast<double>(back_on) / steps};
}

TEST(ReadingSensorNoise, PerReadingFlipsBothWays) {
  const Shares sh = sensor_shares(scenario::SensorNoise::kPerReading, 0.1);
  EXPECT_NEAR(sh.front, 0.1, 0.015);
  EXPECT_NEAR(sh.back, 0.1, 0.015);
}

TEST(ReadingSensorNoise, FalsePositiveNeverHidesAnObstacle) {
  const Shares sh = sensor_shares(scenario::SensorNoise::kFalsePositive, 0.1);
  EXPECT_EQ(sh.front, 0.0);
  EXPECT_NEAR(sh.back, 0.1, 0.015);
}

TEST(ReadingSensorNoise, PerDecisionIsTheLevelPerCadence) {
  const Shares sh = sensor_shares(scenario::SensorNoise::kPerDecision, 0.5);  // cadence 100: 0.005 per step
  EXPECT_NEAR(sh.back, 0.005, 0.002);
  EXPECT_NEAR(sh.front, 0.005, 0.002);
}

}  // namespace
}  // namespace swarm::world
