// fitDropEdgeLines on hand-made edge points: a landing's front edge and one open side, points
// off both, and too few points.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "stairnet/geometry/drop_edge_line.hpp"

namespace stairnet {
namespace {

DropEdgePoint at(double x, double y, double z = 0.0) {
  DropEdgePoint p;
  p.point = Eigen::Vector3d(x, y, z);
  p.tolerance = 0.02;
  return p;
}

TEST(DropEdgeLine, FrontEdgeAndOpenSideAreTwoLinesMostSupportedFirst) {
  std::vector<DropEdgePoint> points;
  // The front edge x = 2 for y in [-0.5, 0.5] (30 points, +-1 cm), at the floor's height
  // (z = 0.3: the fit is horizontal whatever the height).
  for (int i = 0; i < 30; ++i)
    points.push_back(at(2.0 + (i % 2 ? 0.01 : -0.01), -0.5 + i / 29.0, 0.3));
  // The side y = 0.5 for x in [0.8, 1.9] (15 points).
  for (int i = 0; i < 15; ++i) points.push_back(at(0.8 + 1.1 * i / 14.0, 0.5));
  // Two strays.
  points.push_back(at(1.2, -0.2));
  points.push_back(at(3.0, 1.4));
  const std::vector<DropEdgeLine> lines = fitDropEdgeLines(points, Eigen::Vector3d::UnitZ(), 10);
  ASSERT_EQ(lines.size(), 2u);
  // Front: along y through x = 2, in the horizontal plane through the origin.
  EXPECT_NEAR(std::abs(lines[0].direction.y()), 1.0, 1e-3);
  EXPECT_NEAR(lines[0].centre.x(), 2.0, 0.005);
  EXPECT_NEAR(lines[0].centre.z(), 0.0, 1e-9);
  EXPECT_EQ(lines[0].inliers.size(), 30u);
  EXPECT_NEAR(lines[0].median_residual, 0.01, 0.002);
  // Side: along x through y = 0.5; the front's last point (2.0, 0.5) went to the front.
  EXPECT_NEAR(std::abs(lines[1].direction.x()), 1.0, 1e-3);
  EXPECT_NEAR(lines[1].centre.y(), 0.5, 0.005);
  EXPECT_EQ(lines[1].inliers.size(), 15u);
  for (const int i : lines[1].inliers) EXPECT_GE(i, 30);
}

TEST(DropEdgeLine, TooFewPointsGiveNoLine) {
  std::vector<DropEdgePoint> points;
  for (int i = 0; i < 9; ++i) points.push_back(at(2.0, 0.1 * i));
  EXPECT_TRUE(fitDropEdgeLines(points, Eigen::Vector3d::UnitZ(), 10).empty());
  EXPECT_EQ(fitDropEdgeLines(points, Eigen::Vector3d::UnitZ(), 9).size(), 1u);
}

TEST(DropEdgeLine, ScatteredPointsGiveNoLine) {
  // A blob's outline (a circle of 1 m radius) has no 10 points within 2 cm of one line.
  std::vector<DropEdgePoint> points;
  for (int i = 0; i < 40; ++i) {
    const double a = 2.0 * M_PI * i / 40.0;
    points.push_back(at(3.0 + std::cos(a), std::sin(a)));
  }
  EXPECT_TRUE(fitDropEdgeLines(points, Eigen::Vector3d::UnitZ(), 10).empty());
}

}  // namespace
}  // namespace stairnet
