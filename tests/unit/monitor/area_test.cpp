// Union area and the per-robot area contributions a(k), l(k).
#include <gtest/gtest.h>

#include "common/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "monitor/core/geometry.hpp"

namespace swarm::monitor {
namespace {

using swarm::kPi;

double disc(double r) { return kPi * r * r; }

/// Area of the intersection (lens) of two discs of radius r at distance d < 2r.
double lens(double r, double d) {
  return 2.0 * r * r * std::acos(d / (2.0 * r)) - 0.5 * d * std::sqrt(4.0 * r * r - d * d);
}

double two_disc_union(double r, double d) { return d >= 2.0 * r ? 2.0 * disc(r) : 2.0 * disc(r) - lens(r, d); }

struct Estimate {
  double area;
  double standard_error;
};

/// Independent Monte Carlo estimate of the union area over the bounding box.
Estimate monte_carlo(const std::vector<Point>& centres, double r, int samples, unsigned seed) {
  double x0 = centres[0].x(), x1 = x0, y0 = centres[0].y(), y1 = y0;
  for (const Point& c : centres) {
    x0 = std::min(x0, c.x());
    x1 = std::max(x1, c.x());
    y0 = std::min(y0, c.y());
    y1 = std::max(y1, c.y());
  }
  x0 -= r;
  y0 -= r;
  x1 += r;
  y1 += r;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(x0, x1);
  std::uniform_real_distribution<double> uy(y0, y1);
  const double r_sq = r * r;
  long hits = 0;
  for (int s = 0; s < samples; ++s) {
    const double x = ux(rng);
    const double y = uy(rng);
    for (const Point& c : centres) {
      const double dx = x - c.x();
      const double dy = y - c.y();
      if (dx * dx + dy * dy <= r_sq) {
        ++hits;
        break;
      }
    }
  }
  const double box = (x1 - x0) * (y1 - y0);
  const double p = static_cast<double>(hits) / samples;
  return {box * p, box * std::sqrt(p * (1.0 - p) / samples)};
}

// ---- closed forms ------------------------------------------------------------

TEST(UnionArea, EmptyAndZeroRadius) {
  EXPECT_EQ(union_area({}, 3.0), 0.0);
  const std::vector<Point> one{{1.0, 2.0}};
  EXPECT_EQ(union_area(one, 0.0), 0.0);
}

TEST(UnionArea, SingleDisc) {
  for (double r : {0.5, 1.0, 40.0}) {
    const std::vector<Point> one{{123.0, -45.0}};
    EXPECT_NEAR(union_area(one, r), disc(r), 1e-12 * disc(r)) << r;
  }
}

TEST(UnionArea, TwoDiscsLens) {
  const double r = 40.0;
  for (double d : {1e-9, 0.5, 5.0, 20.0, 40.0, 56.5, 79.0, 79.999999}) {
    const std::vector<Point> pts{{10.0, 20.0}, {10.0 + d * 0.6, 20.0 + d * 0.8}};
    EXPECT_NEAR(union_area(pts, r), two_disc_union(r, d), 1e-9 * disc(r)) << d;
  }
}

TEST(UnionArea, DisjointDiscsAdd) {
  const double r = 3.0;
  const std::vector<Point> pts{{0.0, 0.0}, {10.0, 0.0}, {0.0, 10.0}, {-7.0, -7.0}};
  EXPECT_NEAR(union_area(pts, r), 4.0 * disc(r), 1e-12 * disc(r));
}

TEST(UnionArea, DuplicatesCountOnce) {
  const double r = 5.0;
  const std::vector<Point> same{{1.0, 1.0}, {1.0, 1.0}, {1.0, 1.0}};
  EXPECT_NEAR(union_area(same, r), disc(r), 1e-12 * disc(r));
  const std::vector<Point> pair_dup{{0.0, 0.0}, {6.0, 0.0}, {0.0, 0.0}, {6.0, 0.0}, {6.0, 0.0}};
  EXPECT_NEAR(union_area(pair_dup, r), two_disc_union(r, 6.0), 1e-10 * disc(r));
}

TEST(UnionArea, NearDuplicatesAreContinuous) {
  const double r = 5.0;
  const std::vector<Point> pts{{0.0, 0.0}, {1e-13, -1e-13}};
  EXPECT_NEAR(union_area(pts, r), disc(r), 1e-9);
}

TEST(UnionArea, TangentDiscs) {
  const double r = 2.5;
  const std::vector<Point> two{{0.0, 0.0}, {5.0, 0.0}};
  EXPECT_NEAR(union_area(two, r), 2.0 * disc(r), 1e-12 * disc(r));
  // A chain of mutually tangent discs and a tangent triangle.
  const std::vector<Point> chain{{0.0, 0.0}, {5.0, 0.0}, {10.0, 0.0}, {15.0, 0.0}};
  EXPECT_NEAR(union_area(chain, r), 4.0 * disc(r), 1e-12 * disc(r));
  const std::vector<Point> triangle{{0.0, 0.0}, {5.0, 0.0}, {2.5, 2.5 * std::sqrt(3.0)}};
  EXPECT_NEAR(union_area(triangle, r), 3.0 * disc(r), 1e-9 * disc(r));
  // Barely overlapping converges to the tangent value.
  const std::vector<Point> almost{{0.0, 0.0}, {5.0 - 1e-12, 0.0}};
  EXPECT_NEAR(union_area(almost, r), 2.0 * disc(r), 1e-9 * disc(r));
}

TEST(UnionArea, InvariantUnderTranslationAndOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  std::vector<Point> pts;
  for (int i = 0; i < 25; ++i) pts.emplace_back(u(rng), u(rng));
  const double r = 10.0;
  const double base = union_area(pts, r);
  std::vector<Point> moved = pts;
  for (Point& p : moved) p += Point(1.0e5, -3.0e5);
  EXPECT_NEAR(union_area(moved, r), base, 1e-7 * base);
  std::vector<Point> shuffled = pts;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  EXPECT_NEAR(union_area(shuffled, r), base, 1e-10 * base);
  // Scaling centres and radius by s scales the area by s^2.
  std::vector<Point> scaled = pts;
  for (Point& p : scaled) p *= 2.0;
  EXPECT_NEAR(union_area(scaled, 2.0 * r), 4.0 * base, 1e-10 * base);
}

// ---- Monte Carlo ---------------------------------------------------------------

void expect_matches_monte_carlo(const std::vector<Point>& pts, double r, unsigned seed) {
  const double exact = union_area(pts, r);
  const Estimate mc = monte_carlo(pts, r, 400000, seed);
  EXPECT_NEAR(exact, mc.area, 4.0 * mc.standard_error)
      << pts.size() << " discs, exact " << exact << ", MC " << mc.area << " +- " << mc.standard_error;
}

TEST(UnionArea, MatchesMonteCarloOnRandomConfigurations) {
  std::mt19937 rng(20240611);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 5 + static_cast<int>(rng() % 26);  // 5..30 discs
    const double spread = 20.0 + 10.0 * static_cast<double>(trial);
    std::uniform_real_distribution<double> u(-spread, spread);
    std::vector<Point> pts;
    for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng));
    if (trial % 4 == 0) pts.push_back(pts.front());  // an exact duplicate
    expect_matches_monte_carlo(pts, 15.0, 1000U + static_cast<unsigned>(trial));
  }
}

TEST(UnionArea, MatchesMonteCarloOnDegenerateConfigurations) {
  const double r = 10.0;
  // Three circles through one common point (the origin).
  std::vector<Point> triple;
  for (int i = 0; i < 3; ++i) {
    const double t = 2.0 * kPi * i / 3.0;
    triple.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  expect_matches_monte_carlo(triple, r, 11);
  // A hexagonal ring at distance r whose discs cover the centre circle exactly.
  std::vector<Point> flower{{0.0, 0.0}};
  for (int i = 0; i < 6; ++i) {
    const double t = 2.0 * kPi * i / 6.0;
    flower.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  expect_matches_monte_carlo(flower, r, 12);
  // A square lattice with spacing equal to the diameter (all tangencies).
  std::vector<Point> grid;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) grid.emplace_back(2.0 * r * i, 2.0 * r * j);
  EXPECT_NEAR(union_area(grid, r), 16.0 * disc(r), 1e-9 * 16.0 * disc(r));
  // A triangular lattice with spacing r (heavy overlap, many triple points).
  std::vector<Point> tri;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) tri.emplace_back(r * (i + 0.5 * j), r * std::sqrt(3.0) / 2.0 * j);
  expect_matches_monte_carlo(tri, r, 13);
}

// ---- contributions a(k) and l(k) ------------------------------------------------

TEST(AreaContribution, UpperClosedForms) {
  const double R = 40.0;
  EXPECT_NEAR(area_upper_contribution(0, R), disc(R), 1e-9);
  // k = 1: two discs at distance R.
  EXPECT_NEAR(area_upper_contribution(1, R), two_disc_union(R, R) / 2.0, 1e-9 * disc(R));
  // k = 2: equilateral triangle of side R (circumradius R / sqrt(3)).
  std::vector<Point> tri;
  for (int i = 0; i < 3; ++i) {
    const double t = 2.0 * kPi * i / 3.0;
    tri.emplace_back(R / std::sqrt(3.0) * std::cos(t), R / std::sqrt(3.0) * std::sin(t));
  }
  EXPECT_NEAR(area_upper_contribution(2, R), union_area(tri, R) / 3.0, 1e-9 * disc(R));
  // k = 3: square whose diagonal is R.
  const double h = R / 2.0;
  const std::vector<Point> sq{{h, 0.0}, {0.0, h}, {-h, 0.0}, {0.0, -h}};
  EXPECT_NEAR(area_upper_contribution(3, R), union_area(sq, R) / 4.0, 1e-9 * disc(R));
}

TEST(AreaContribution, UpperDecreasesWithDegree) {
  const double R = 40.0;
  double previous = area_upper_contribution(0, R);
  for (int k = 1; k <= 60; ++k) {
    const double a = area_upper_contribution(k, R);
    EXPECT_LT(a, previous) << k;
    // The union is inside the disc of radius R + rho <= R + R / (2 sin(pi/3)).
    EXPECT_LE(a * (k + 1), disc(R + R / std::sqrt(3.0)) + 1e-6) << k;
    EXPECT_GE(a * (k + 1), disc(R)) << k;
    previous = a;
  }
}

TEST(AreaContribution, LowerClosedForms) {
  const double R = 40.0;
  const double s = 8.0;
  EXPECT_NEAR(area_packed_contribution(0, R, s), disc(R), 1e-9);
  EXPECT_NEAR(area_packed_contribution(1, R, s), two_disc_union(R, s) / 2.0, 1e-9 * disc(R));
  // k = 2 grows the compact equilateral triangle of side s.
  const std::vector<Point> tri{{0.0, 0.0}, {s, 0.0}, {0.5 * s, s * std::sqrt(3.0) / 2.0}};
  EXPECT_NEAR(area_packed_contribution(2, R, s), union_area(tri, R) / 3.0, 1e-9 * disc(R));
  // k = 6: the origin with its full hexagon of neighbours.
  std::vector<Point> hex{{0.0, 0.0}};
  for (int i = 0; i < 6; ++i) {
    const double t = 2.0 * kPi * i / 6.0;
    hex.emplace_back(s * std::cos(t), s * std::sin(t));
  }
  EXPECT_NEAR(area_packed_contribution(6, R, s), union_area(hex, R) / 7.0, 1e-9 * disc(R));
}

TEST(AreaContribution, LowerIsDeterministicAndDecreasing) {
  const double R = 40.0;
  const double s = 8.0;
  double previous = area_packed_contribution(0, R, s);
  for (int k = 1; k <= 60; ++k) {
    const double l = area_packed_contribution(k, R, s);
    EXPECT_EQ(l, area_packed_contribution(k, R, s));
    EXPECT_LT(l, previous) << k;
    previous = l;
  }
}

// l(k) <= a(k) holds for R = 40, spacing = 8 only up to k = 27. From k = 28
// on the a(k) ring (adjacent chord 2*rho*sin(pi/(k+1)) ~ 4.3 < 8) packs its
// discs closer than the avoidance range allows, so its union becomes smaller
// than that of any lattice cluster of spacing 8 (an area-greedy lattice growth
// crosses too, at k = 29). Values at the crossover: l(28) = 389.630 vs
// a(28) = 389.610, l(30) = 371.92 vs a(30) = 364.52.
TEST(AreaContribution, LowerNotAboveUpper) {
  const double R = 40.0;
  const double s = 8.0;
  for (int k = 0; k <= 27; ++k) {
    EXPECT_LE(area_packed_contribution(k, R, s), area_upper_contribution(k, R) + 1e-9) << "k = " << k;
  }
}

TEST(AreaContribution, LowerAboveUpperBeyondFeasibleRing) {
  // Documents the crossover described above (not a desired property).
  const double R = 40.0;
  const double s = 8.0;
  for (int k = 28; k <= 30; ++k) {
    EXPECT_GT(area_packed_contribution(k, R, s), area_upper_contribution(k, R)) << "k = " << k;
  }
}

// Appendix B grows its clusters on the triangular grid through hexagons whose
// sides alternate a and b lattice steps (fig. 8.15, 8.17: 3, 6, 9, 12 = 2:1,
// 18 = 1:3, 27 = 3:2, 36 = 2:4, 48 = 4:3, 60 = 3:5 robots). The numeric growth
// (nearest free lattice point to the centroid) reproduces the hexagons 1:1,
// 2:1, 3:2 and 4:3 exactly; at the other sizes it finds a slightly more compact
// cluster than the thesis's hexagon (a triangle at 6), so its l(k) is lower,
// by less than 1 %, and still a lower bound.
std::vector<Point> lattice_hexagon(int a, int b, double s) {
  // An up-pointing triangle of side a + 2b with its three corners of side b - 1 cut.
  std::vector<Point> pts;
  const int side = a + 2 * b;
  for (int i = 0; i <= side; ++i) {
    for (int j = 0; i + j <= side; ++j) {
      const int k = side - i - j;
      if (j + k < b || i + k < b || i + j < b) continue;
      pts.emplace_back(s * (i + 0.5 * j), s * std::sqrt(3.0) / 2.0 * j);
    }
  }
  return pts;
}

TEST(AreaContribution, LowerFollowsTheThesisHexagons) {
  const double R = 40.0;
  const double s = 8.0;
  struct Shape {
    int a, b, robots;
    bool exact;
  };
  for (const Shape& h : {Shape{1, 0, 3, true}, Shape{2, 0, 6, false}, Shape{1, 1, 7, true}, Shape{2, 1, 12, true},
                         Shape{3, 1, 18, false}, Shape{3, 2, 27, true}, Shape{4, 2, 36, false}, Shape{4, 3, 48, true},
                         Shape{5, 3, 60, false}}) {
    const auto pts = lattice_hexagon(h.a, h.b, s);
    ASSERT_EQ(static_cast<int>(pts.size()), h.robots) << h.a << ":" << h.b;
    const double thesis = union_area(pts, R) / h.robots;
    const double ours = area_packed_contribution(h.robots - 1, R, s);
    if (h.exact) {
      EXPECT_NEAR(ours, thesis, 1e-9 * thesis) << h.a << ":" << h.b;
    } else {
      EXPECT_LT(ours, thesis) << h.a << ":" << h.b;
      EXPECT_GT(ours, 0.99 * thesis) << h.a << ":" << h.b;
    }
  }
}

// Appendix A places the k + 1 discs on the largest circle that keeps them all
// within R of each other: radius R/2 for an even count, R / (2 cos(pi/2n)) for
// an odd count n; the farthest pair is then exactly R apart.
TEST(AreaContribution, UpperRingRadiusOfTheThesis) {
  const double R = 40.0;
  for (int n = 2; n <= 12; ++n) {
    const double rho = n % 2 == 0 ? R / 2.0 : R / (2.0 * std::cos(kPi / (2.0 * n)));
    std::vector<Point> ring;
    for (int i = 0; i < n; ++i) ring.emplace_back(rho * std::cos(2.0 * kPi * i / n), rho * std::sin(2.0 * kPi * i / n));
    double farthest = 0.0;
    for (const auto& p : ring)
      for (const auto& q : ring) farthest = std::max(farthest, (p - q).norm());
    EXPECT_NEAR(farthest, R, 1e-9) << n;
    EXPECT_NEAR(area_upper_contribution(n - 1, R), union_area(ring, R) / n, 1e-9 * R * R) << n;
  }
}

}  // namespace
}  // namespace swarm::monitor
