// Centroid and axial ratio.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "monitor/core/geometry.hpp"

namespace swarm::monitor {
namespace {

TEST(Centroid, Mean) {
  EXPECT_EQ(centroid({}), Point(0.0, 0.0));
  const std::vector<Point> one{{3.0, -4.0}};
  EXPECT_EQ(centroid(one), Point(3.0, -4.0));
  const std::vector<Point> pts{{0.0, 0.0}, {4.0, 0.0}, {4.0, 2.0}, {0.0, 2.0}};
  EXPECT_NEAR(centroid(pts).x(), 2.0, 1e-15);
  EXPECT_NEAR(centroid(pts).y(), 1.0, 1e-15);
}

TEST(AxialRatio, VerticalLineAboveOne) {
  const std::vector<Point> pts{{5.0, 0.0}, {5.0, 10.0}, {5.0, 20.0}, {5.0, 35.0}};
  const double ratio = axial_ratio(pts);
  EXPECT_GT(ratio, 1.0);
  EXPECT_EQ(ratio, std::numeric_limits<double>::infinity());
  // Nearly vertical: large but finite.
  const std::vector<Point> near{{5.0, 0.0}, {5.1, 10.0}, {4.9, 20.0}};
  EXPECT_GT(axial_ratio(near), 1000.0);
  EXPECT_TRUE(std::isfinite(axial_ratio(near)));
}

TEST(AxialRatio, HorizontalLineBelowOne) {
  const std::vector<Point> pts{{0.0, 7.0}, {10.0, 7.0}, {30.0, 7.0}};
  EXPECT_LT(axial_ratio(pts), 1.0);
  EXPECT_EQ(axial_ratio(pts), 0.0);
}

TEST(AxialRatio, SquareIsOne) {
  const std::vector<Point> square{{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
  EXPECT_NEAR(axial_ratio(square), 1.0, 1e-12);
  const std::vector<Point> rotated{{0.0, 1.0}, {1.0, 0.0}, {0.0, -1.0}, {-1.0, 0.0}};
  EXPECT_NEAR(axial_ratio(rotated), 1.0, 1e-12);
}

TEST(AxialRatio, DegenerateIsOne) {
  EXPECT_EQ(axial_ratio({}), 1.0);
  const std::vector<Point> one{{2.0, 3.0}};
  EXPECT_EQ(axial_ratio(one), 1.0);
  const std::vector<Point> same{{2.0, 3.0}, {2.0, 3.0}};
  EXPECT_EQ(axial_ratio(same), 1.0);
}

TEST(AxialRatio, Rectangle) {
  // 2 wide, 6 tall: ratio (3^2) / (1^2) = 9.
  const std::vector<Point> rect{{-1.0, -3.0}, {1.0, -3.0}, {1.0, 3.0}, {-1.0, 3.0}};
  EXPECT_NEAR(axial_ratio(rect), 9.0, 1e-12);
}

}  // namespace
}  // namespace swarm::monitor
