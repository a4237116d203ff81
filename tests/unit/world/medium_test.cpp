// Unit tests of the radio medium and the sensors (world_server/core/medium.hpp).
#include "world_server/core/medium.hpp"
#include "common/numbers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

namespace swarm::world {
namespace {

using swarm::kPi;
using scenario::Obstacle;

std::vector<int> brute_within(const std::vector<Point>& pts, const Point& q, double r, int skip) {
  std::vector<int> out;
  for (std::size_t j = 0; j < pts.size(); ++j) {
    if (static_cast<int>(j) != skip && (pts[j] - q).squaredNorm() <= r * r) {
      out.push_back(static_cast<int>(j));
    }
  }
  return out;
}

std::vector<Point> random_points(std::mt19937_64& rng, std::size_t n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<Point> pts(n);
  for (auto& p : pts) p = Point(u(rng), u(rng));
  return pts;
}

/// Checks within(), for_each_within() and within_point() against brute force.
void expect_grid_matches(const std::vector<Point>& pts, double cell, double radius,
                         std::mt19937_64& rng) {
  const SpatialGrid grid(pts, cell);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int ii = static_cast<int>(i);
    const auto expected = brute_within(pts, pts[i], radius, ii);
    ASSERT_EQ(grid.within(ii, radius), expected) << "i=" << i << " r=" << radius << " cell=" << cell;
    std::vector<int> visited;
    grid.for_each_within(ii, radius, [&](int j) { visited.push_back(j); });
    ASSERT_EQ(visited, expected);
  }
  std::uniform_real_distribution<double> u(-250.0, 250.0);
  for (int k = 0; k < 50; ++k) {
    const Point q(u(rng), u(rng));
    ASSERT_EQ(grid.within_point(q, radius), brute_within(pts, q, radius, -1));
  }
  if (!pts.empty()) {  // a query point exactly on a data point is included
    ASSERT_EQ(grid.within_point(pts[0], radius), brute_within(pts, pts[0], radius, -1));
  }
}

// ---------------------------------------------------------------- grid

TEST(SpatialGridTest, MatchesBruteForceOnRandomPointsWithNegativeCoordinates) {
  std::mt19937_64 rng(12345);
  for (const std::size_t n : {0UL, 1UL, 2UL, 50UL, 400UL}) {
    for (const double cell : {10.0, 40.0}) {
      const auto pts = random_points(rng, n, -200.0, 200.0);
      for (const double frac : {1.0, 0.999, 0.5, 0.1, 0.0}) {
        expect_grid_matches(pts, cell, cell * frac, rng);
      }
    }
  }
}

TEST(SpatialGridTest, MatchesBruteForceWithPointsExactlyAtRange) {
  // Integer lattice of spacing 8: many pairs at exactly 40 ((5,0)*8, (3,4)*8, (4,3)*8),
  // many points exactly on cell boundaries (multiples of 40), negative coordinates.
  std::vector<Point> pts;
  for (int a = -12; a <= 12; ++a) {
    for (int b = -12; b <= 12; ++b) pts.emplace_back(8.0 * a, 8.0 * b);
  }
  std::mt19937_64 rng(7);
  std::shuffle(pts.begin(), pts.end(), rng);
  for (const double r : {40.0, 32.0, 24.0, 8.0}) expect_grid_matches(pts, 40.0, r, rng);
  expect_grid_matches(pts, 8.0, 8.0, rng);
}

TEST(SpatialGridTest, ExactRangeIsInclusiveAcrossNegativeCells) {
  const std::vector<Point> pts{{0.0, 0.0},       {40.0, 0.0},     {-40.0, 0.0},  {0.0, 40.0},
                               {0.0, -40.0},     {24.0, -32.0},   {-24.0, 32.0}, {40.0, 0.001},
                               {-40.001, 0.0},   {-28.28, -28.28}, {-80.0, -40.0}};
  const SpatialGrid grid(pts, 40.0);
  // 1..6 at exactly 40, 9 at 39.995; 7 and 8 just beyond.
  EXPECT_EQ(grid.within(0, 40.0), (std::vector<int>{1, 2, 3, 4, 5, 6, 9}));
  EXPECT_EQ(grid.within(2, 40.0), (std::vector<int>{0, 6, 8, 9}));
  EXPECT_EQ(grid.within(10, 40.0), (std::vector<int>{}));
  // 2, 4 and 10 exactly at 40; 8 just beyond.
  EXPECT_EQ(grid.within_point(Point(-40.0, -40.0), 40.0), (std::vector<int>{2, 4, 9, 10}));
}

TEST(SpatialGridTest, RandomPointsOnCellBoundariesAndRandomRadii) {
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> ui(-30, 30);
  std::uniform_real_distribution<double> ur(0.0, 1.0);
  for (int rep = 0; rep < 5; ++rep) {
    std::vector<Point> pts;
    for (int k = 0; k < 300; ++k) pts.emplace_back(5.0 * ui(rng), 5.0 * ui(rng));
    const double cell = 20.0;
    expect_grid_matches(pts, cell, cell, rng);
    expect_grid_matches(pts, cell, cell * ur(rng), rng);
  }
}

TEST(SpatialGridTest, CrowdedQueriesUseTheMergePath) {
  // More than 64 hits per query (the in-place buffer) forces the k-way merge.
  std::mt19937_64 rng(31);
  const auto pts = random_points(rng, 600, -30.0, 30.0);
  expect_grid_matches(pts, 40.0, 40.0, rng);
  expect_grid_matches(pts, 40.0, 20.0, rng);
}

TEST(SpatialGridTest, SparseLayoutsWithOutliersAndHugeCoordinates) {
  // Bounding box of cells far larger than N: the sorted-key fallback.
  std::mt19937_64 rng(13);
  auto pts = random_points(rng, 200, -100.0, 100.0);
  pts.emplace_back(1e6, -1e6);
  pts.emplace_back(1e6 + 3.0, -1e6 + 4.0);   // exactly 5 from the previous one
  pts.emplace_back(-1e12, 1e12);             // beyond the cell clamp
  pts.emplace_back(-1e12 + 0.5, 1e12);
  pts.emplace_back(-1e12 + 50.0, 1e12);
  expect_grid_matches(pts, 5.0, 5.0, rng);
  expect_grid_matches(pts, 40.0, 40.0, rng);
  const SpatialGrid grid(pts, 5.0);
  EXPECT_EQ(grid.within(200, 5.0), (std::vector<int>{201}));
  EXPECT_EQ(grid.within(202, 5.0), (std::vector<int>{203}));
}

TEST(SpatialGridTest, RadiusLargerThanCellIsStillCorrect) {
  std::mt19937_64 rng(5);
  const auto pts = random_points(rng, 300, -200.0, 200.0);
  for (const double r : {25.0, 60.0, 1000.0}) expect_grid_matches(pts, 10.0, r, rng);
}

TEST(SpatialGridTest, NegativeRadiusFindsNothingAndBadCellThrows) {
  const std::vector<Point> pts{{0.0, 0.0}, {0.0, 0.0}};
  const SpatialGrid grid(pts, 1.0);
  EXPECT_EQ(grid.within(0, 0.0), (std::vector<int>{1}));  // coincident point, radius 0
  EXPECT_TRUE(grid.within(0, -1.0).empty());
  EXPECT_THROW(grid.within(2, 1.0), std::out_of_range);
  EXPECT_THROW(SpatialGrid(pts, 0.0), std::invalid_argument);
  EXPECT_THROW(SpatialGrid(pts, -3.0), std::invalid_argument);
}

// ---------------------------------------------------------------- radio

TEST(RadioTest, LossZeroReceiversAreExactlyAliveInRangeRobots) {
  std::mt19937_64 cfg(2024);
  std::bernoulli_distribution alive_d(0.8);
  for (int rep = 0; rep < 20; ++rep) {
    const std::size_t n = 1 + cfg() % 200;
    const double side = 50.0 + static_cast<double>(cfg() % 300);
    const auto pts = random_points(cfg, n, -side, side);
    std::vector<std::uint8_t> alive(n);
    for (auto& a : alive) a = alive_d(cfg) ? 1 : 0;
    const double range = 40.0;
    const SpatialGrid grid(pts, range);
    std::mt19937_64 rng(1);
    const std::mt19937_64 before = rng;
    for (std::size_t s = 0; s < n; ++s) {
      std::vector<int> expected;
      if (alive[s] != 0) {
        for (const int j : brute_within(pts, pts[s], range, static_cast<int>(s))) {
          if (alive[static_cast<std::size_t>(j)] != 0) expected.push_back(j);
        }
      }
      ASSERT_EQ(radio_receivers(grid, pts, alive, static_cast<int>(s), range, 0.0, rng), expected);
    }
    EXPECT_TRUE(rng == before) << "no draws at loss 0";
  }
}

TEST(RadioTest, DeadRobotsNeverReceiveAndDeadSenderReachesNoOne) {
  const std::vector<Point> pts{{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}, {3.0, 0.0}};
  const std::vector<std::uint8_t> alive{1, 0, 1, 0};
  const SpatialGrid grid(pts, 40.0);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(radio_receivers(grid, pts, alive, 0, 40.0, 0.0, rng), (std::vector<int>{2}));
    const auto lossy = radio_receivers(grid, pts, alive, 2, 40.0, 0.5, rng);
    for (const int j : lossy) EXPECT_EQ(alive[static_cast<std::size_t>(j)], 1);
  }
  const std::mt19937_64 before = rng;
  EXPECT_TRUE(radio_receivers(grid, pts, alive, 1, 40.0, 0.5, rng).empty());
  EXPECT_TRUE(rng == before);
}

TEST(RadioTest, RobotJustBeyondRangeNeverReceives) {
  const std::vector<Point> pts{{-10.0, -10.0}, {30.0, -10.0}, {30.0001, -10.0}, {-10.0, -50.0001}};
  const std::vector<std::uint8_t> alive{1, 1, 1, 1};
  const SpatialGrid grid(pts, 40.0);
  std::mt19937_64 rng(4);
  EXPECT_EQ(radio_receivers(grid, pts, alive, 0, 40.0, 0.0, rng), (std::vector<int>{1}));
}

TEST(RadioTest, LossRateWithinFourStandardErrors) {
  std::mt19937_64 cfg(8);
  const auto pts = random_points(cfg, 20, 0.0, 20.0);  // all pairwise within 40
  const std::vector<std::uint8_t> alive(20, 1);
  const SpatialGrid grid(pts, 40.0);
  std::mt19937_64 rng(77);
  const double loss = 0.1;
  const int broadcasts = 20000;
  std::int64_t offered = 0;
  std::int64_t received = 0;
  for (int b = 0; b < broadcasts; ++b) {
    const int sender = b % 20;
    offered += 19;
    received += static_cast<std::int64_t>(
        radio_receivers(grid, pts, alive, sender, 40.0, loss, rng).size());
  }
  const double n = static_cast<double>(offered);
  const double dropped = static_cast<double>(offered - received) / n;
  const double se = std::sqrt(loss * (1.0 - loss) / n);
  EXPECT_NEAR(dropped, loss, 4.0 * se) << "measured drop fraction " << dropped;
}

TEST(RadioTest, OneDrawPerInRangeAliveReceiverInAscendingOrder) {
  const std::vector<Point> pts{{0, 0}, {1, 0}, {2, 0}, {100, 0}, {3, 0}, {4, 0}};
  const std::vector<std::uint8_t> alive{1, 1, 0, 1, 1, 1};
  const SpatialGrid grid(pts, 40.0);
  const double loss = 0.5;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    std::mt19937_64 rng(seed);
    std::mt19937_64 ref(seed);
    const auto got = radio_receivers(grid, pts, alive, 0, 40.0, loss, rng);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<int> expected;
    for (const int j : {1, 4, 5}) {
      if (!(u(ref) < loss)) expected.push_back(j);
    }
    EXPECT_EQ(got, expected);
    EXPECT_TRUE(rng == ref) << "exactly one draw per in-range alive receiver";
  }
}

TEST(RadioTest, SameSeedSameResult) {
  std::mt19937_64 cfg(11);
  const auto pts = random_points(cfg, 300, -100.0, 100.0);
  std::vector<std::uint8_t> alive(300, 1);
  alive[5] = alive[17] = 0;
  const SpatialGrid grid(pts, 40.0);
  auto run = [&](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<std::vector<int>> all;
    for (int s = 0; s < 300; ++s) all.push_back(radio_receivers(grid, pts, alive, s, 40.0, 0.3, rng));
    return all;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

// ---------------------------------------------------------------- IR

constexpr double kIr = 8.0;
constexpr double kBody = 2.0;

/// IR reading of robot 0 at the origin with heading theta, others at the given points.
IrReading ir_of(double theta, const std::vector<Point>& others,
                const std::vector<Obstacle>& obstacles = {}, double cell = 40.0) {
  std::vector<Pose> poses{{Point(0.0, 0.0), theta}};
  for (const auto& p : others) poses.push_back({p, 0.0});
  std::vector<Point> pos;
  for (const auto& p : poses) pos.push_back(p.position);
  const SpatialGrid grid(pos, cell);
  return sense_ir(0, poses, grid, kIr, kBody, obstacles);
}

constexpr IrReading kNone{false, false, false};
constexpr IrReading kFl{true, false, false};
constexpr IrReading kFr{false, true, false};
constexpr IrReading kBack{false, false, true};
constexpr IrReading kAll{true, true, true};

Point polar(double r, double deg) { return {r * std::cos(deg * kPi / 180.0), r * std::sin(deg * kPi / 180.0)}; }

TEST(IrTest, SectorsOfOtherRobots) {
  EXPECT_EQ(ir_of(0.0, {{4.0, 4.0}}), kFl);    // ahead-left
  EXPECT_EQ(ir_of(0.0, {{4.0, -4.0}}), kFr);   // ahead-right
  EXPECT_EQ(ir_of(0.0, {{-5.0, 0.0}}), kBack);  // behind
  EXPECT_EQ(ir_of(0.0, {polar(6.0, 140.0)}), kBack);
  EXPECT_EQ(ir_of(0.0, {polar(6.0, -140.0)}), kBack);
  EXPECT_EQ(ir_of(0.0, {{5.0, 0.0}}), kFl);    // bearing 0 belongs to front_left
  EXPECT_EQ(ir_of(0.0, {{0.0, 5.0}}), kFl);    // +90 degrees
  EXPECT_EQ(ir_of(0.0, {{0.0, -5.0}}), kFr);   // -90 degrees
  EXPECT_EQ(ir_of(0.0, {}), kNone);
  EXPECT_EQ(ir_of(0.0, {{4.0, 4.0}, {4.0, -4.0}, {-5.0, 0.0}}), kAll);
}

TEST(IrTest, RangeIsInclusive) {
  EXPECT_EQ(ir_of(0.0, {{8.0, 0.0}}), kFl);
  EXPECT_EQ(ir_of(0.0, {{0.0, -8.0}}), kFr);
  EXPECT_EQ(ir_of(0.0, {{-8.0, 0.0}}), kBack);
  EXPECT_EQ(ir_of(0.0, {{8.01, 0.0}}), kNone);
  EXPECT_EQ(ir_of(0.0, {{-8.01, 0.0}}), kNone);
  EXPECT_EQ(ir_of(0.0, {{8.0, 0.0}}, {}, 8.0), kFl);  // grid cell == IR range
  EXPECT_EQ(ir_of(0.0, {{8.01, 0.0}}, {}, 8.0), kNone);
}

TEST(IrTest, SideBearingsInTheGapTriggerNothing) {
  for (const double deg : {100.0, -100.0, 91.0, -91.0, 134.0, -134.0}) {
    EXPECT_EQ(ir_of(0.0, {polar(6.0, deg)}), kNone) << deg;
  }
  EXPECT_EQ(ir_of(0.0, {polar(6.0, 100.0), polar(6.0, -100.0)}), kNone);
}

TEST(IrTest, HeadingRotationIsRespected) {
  const double north = kPi / 2.0;
  EXPECT_EQ(ir_of(north, {{0.0, 5.0}}), kFl);     // straight ahead
  EXPECT_EQ(ir_of(north, {{5.0, 0.0}}), kFr);     // to its right
  EXPECT_EQ(ir_of(north, {{-5.0, 0.0}}), kFl);    // to its left (+90)
  EXPECT_EQ(ir_of(north, {{0.0, -5.0}}), kBack);  // behind (bearing wraps to +pi)
  EXPECT_EQ(ir_of(north, {{4.0, 4.0}}), kFr);     // world 45 deg = bearing -45
  EXPECT_EQ(ir_of(kPi, {{5.0, 0.0}}), kBack);
  EXPECT_EQ(ir_of(kPi, {{-4.0, -4.0}}), kFl);     // world -135 deg = bearing +45
  EXPECT_EQ(ir_of(-kPi / 2.0, {{5.0, 0.0}}), kFl);
  EXPECT_EQ(ir_of(5.0 * kPi / 2.0, {{5.0, 0.0}}), kFr);  // unnormalised heading
  EXPECT_EQ(ir_of(30.0 * kPi / 180.0, {polar(6.0, 130.0)}), kNone);  // bearing 100
  EXPECT_EQ(ir_of(30.0 * kPi / 180.0, {polar(6.0, 190.0)}), kBack);  // bearing 160
}

Obstacle disc(double x, double y, double r) {
  Obstacle o;
  o.kind = Obstacle::Kind::kDisc;
  o.centre = Point(x, y);
  o.radius = r;
  return o;
}

Obstacle box(double x0, double y0, double x1, double y1) {  // counter-clockwise
  Obstacle o;
  o.kind = Obstacle::Kind::kPolygon;
  o.vertices = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return o;
}

TEST(IrTest, DiscObstacleUsesEdgeDistance) {
  // reach = ir_range - body_radius = 6, measured from i's centre to the disc's edge.
  EXPECT_EQ(ir_of(0.0, {}, {disc(9.0, 0.0, 3.0)}), kFl);     // edge at 6 exactly
  EXPECT_EQ(ir_of(0.0, {}, {disc(9.01, 0.0, 3.0)}), kNone);  // edge at 6.01
  EXPECT_EQ(ir_of(0.0, {}, {disc(20.0, 0.0, 14.5)}), kFl);   // far centre, near edge
  EXPECT_EQ(ir_of(0.0, {}, {disc(0.0, -8.0, 3.0)}), kFr);
  EXPECT_EQ(ir_of(0.0, {}, {disc(-7.0, 0.0, 2.0)}), kBack);
  EXPECT_EQ(ir_of(0.0, {}, {disc(0.0, 7.5, 2.0)}), kFl);
  const Point side = polar(8.0, 100.0);
  EXPECT_EQ(ir_of(0.0, {}, {disc(side.x(), side.y(), 3.0)}), kNone);  // bearing 100: gap
  EXPECT_EQ(ir_of(kPi, {}, {disc(9.0, 0.0, 3.0)}), kBack);  // heading respected
  EXPECT_EQ(ir_of(0.0, {}, {disc(1.0, 1.0, 3.0)}), kAll);   // centre inside
}

TEST(IrTest, PolygonObstacleUsesEdgeDistance) {
  EXPECT_EQ(ir_of(0.0, {}, {box(5.0, -10.0, 15.0, 10.0)}), kFl);     // edge point (5,0)
  EXPECT_EQ(ir_of(0.0, {}, {box(6.0, -10.0, 15.0, 10.0)}), kFl);     // exactly 6
  EXPECT_EQ(ir_of(0.0, {}, {box(6.01, -10.0, 15.0, 10.0)}), kNone);  // 6.01
  EXPECT_EQ(ir_of(0.0, {}, {box(5.0, -50.0, 20.0, 50.0)}), kFl);     // all vertices far away
  EXPECT_EQ(ir_of(0.0, {}, {box(4.0, -10.0, 10.0, -4.0)}), kFr);     // corner (4,-4), bearing -45
  EXPECT_EQ(ir_of(0.0, {}, {box(-15.0, -3.0, -5.5, 3.0)}), kBack);
  EXPECT_EQ(ir_of(0.0, {}, {box(-10.0, 5.0, -4.5, 20.0)}), kNone);   // closest (-4.5,5): ~132 deg
  EXPECT_EQ(ir_of(kPi / 2.0, {}, {box(5.0, -10.0, 15.0, 10.0)}), kFr);
  EXPECT_EQ(ir_of(0.0, {}, {box(-1.0, -1.0, 1.0, 1.0)}), kAll);      // centre inside
  Obstacle tri;
  tri.kind = Obstacle::Kind::kPolygon;
  tri.vertices = {{3.0, 10.0}, {3.0, 2.0}, {9.0, 6.0}};  // clockwise still works
  EXPECT_EQ(ir_of(0.0, {}, {tri}), kFl);                 // closest (3,2): ~34 deg
}

TEST(IrTest, RobotsAndObstaclesCombine) {
  EXPECT_EQ(ir_of(0.0, {{4.0, 4.0}}, {disc(-7.0, 0.0, 2.0)}), (IrReading{true, false, true}));
}

// ---------------------------------------------------------------- light

bool lit(const std::vector<Point>& others, const std::vector<Obstacle>& obstacles = {},
         Point beacon = Point(0.0, 100.0)) {
  std::vector<Pose> poses{{Point(0.0, 0.0), 0.3}};
  for (const auto& p : others) poses.push_back({p, 0.0});
  return sense_light(0, poses, kBody, beacon, obstacles);
}

TEST(LightTest, ClearLineIsLit) {
  EXPECT_TRUE(lit({}));
  EXPECT_TRUE(lit({{10.0, 50.0}, {-10.0, 20.0}, {0.0, 103.0}, {5.0, -5.0}}));
}

TEST(LightTest, RobotBodyOnSegmentBlocks) {
  EXPECT_FALSE(lit({{0.0, 50.0}}));
  EXPECT_FALSE(lit({{1.9, 50.0}}));
  EXPECT_FALSE(lit({{-2.0, 50.0}}));  // touching counts
  EXPECT_FALSE(lit({{0.0, 101.5}}));  // covers the beacon
  EXPECT_FALSE(lit({{10.0, 50.0}, {0.0, 60.0}}));
}

TEST(LightTest, RobotSlightlyOffSegmentDoesNotBlock) {
  EXPECT_TRUE(lit({{2.01, 50.0}}));
  EXPECT_TRUE(lit({{-2.01, 50.0}}));
  EXPECT_TRUE(lit({{0.0, 102.01}}));  // beyond the beacon
  // Diagonal segment: point at distance 2.01 from the line y = x.
  const double off = 2.01 / std::sqrt(2.0);
  EXPECT_TRUE(lit({{30.0 + off, 30.0 - off}}, {}, Point(60.0, 60.0)));
  EXPECT_FALSE(lit({{30.0 + 0.99 * off, 30.0 - 0.99 * off}}, {}, Point(60.0, 60.0)));
}

TEST(LightTest, DiscObstacleBlocks) {
  EXPECT_FALSE(lit({}, {disc(3.0, 50.0, 4.0)}));
  EXPECT_FALSE(lit({}, {disc(3.0, 50.0, 3.0)}));  // tangent
  EXPECT_TRUE(lit({}, {disc(3.0, 50.0, 2.9)}));
  EXPECT_TRUE(lit({}, {disc(0.0, 110.0, 5.0)}));  // beyond the beacon
  EXPECT_FALSE(lit({}, {disc(0.0, 100.0, 1.0)}));  // beacon inside
}

TEST(LightTest, PolygonObstacleBlocks) {
  EXPECT_FALSE(lit({}, {box(-5.0, 40.0, 5.0, 45.0)}));   // crosses the segment
  EXPECT_FALSE(lit({}, {box(0.0, 40.0, 5.0, 45.0)}));    // edge on the segment
  EXPECT_TRUE(lit({}, {box(0.5, 40.0, 5.0, 45.0)}));     // beside it
  EXPECT_FALSE(lit({}, {box(-1.0, 99.0, 1.0, 101.0)}));  // beacon inside
  EXPECT_FALSE(lit({}, {box(-1.0, -1.0, 1.0, 1.0)}));    // robot inside
  EXPECT_TRUE(lit({}, {box(-1.0, 101.0, 1.0, 120.0)}));  // beyond the beacon
  Obstacle diamond;
  diamond.kind = Obstacle::Kind::kPolygon;
  diamond.vertices = {{10.0, 50.0}, {20.0, 40.0}, {30.0, 50.0}, {20.0, 60.0}};
  EXPECT_TRUE(lit({}, {diamond}));
  EXPECT_FALSE(lit({}, {diamond}, Point(40.0, 100.0)));  // passes through (20, 50)
  EXPECT_FALSE(lit({}, {diamond}, Point(10.0, 50.0)));  // ends on a vertex: touching
  EXPECT_TRUE(lit({}, {diamond}, Point(9.9, 50.0)));
}

// ---------------------------------------------------------------- timing

TEST(SpatialGridPerf, BuildAndQueryAll1000PointsRadius40) {
  std::mt19937_64 rng(2025);
  const auto pts = random_points(rng, 1000, 0.0, 1000.0);
  std::vector<double> times_us;
  std::size_t pairs = 0;
  for (int rep = 0; rep < 31; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const SpatialGrid grid(pts, 40.0);
    std::size_t count = 0;
    for (int i = 0; i < 1000; ++i) grid.for_each_within(i, 40.0, [&count](int) { ++count; });
    const auto t1 = std::chrono::steady_clock::now();
    times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    pairs = count;
  }
  std::sort(times_us.begin(), times_us.end());
  std::size_t brute = 0;
  for (int i = 0; i < 1000; ++i) brute += brute_within(pts, pts[static_cast<std::size_t>(i)], 40.0, i).size();
  EXPECT_EQ(pairs, brute);
  std::printf("[ timing   ] grid build + all-neighbour query, N=1000, r=40, 1000x1000: median %.1f us "
              "(min %.1f, max %.1f, %zu ordered pairs)\n",
              times_us[times_us.size() / 2], times_us.front(), times_us.back(), pairs);
  RecordProperty("median_us", static_cast<int>(times_us[times_us.size() / 2]));
}

}  // namespace
}  // namespace swarm::world
