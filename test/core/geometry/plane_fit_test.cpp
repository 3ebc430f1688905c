#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "stairnet/geometry/plane_fit.hpp"

namespace stairnet {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// A 20 x 20 grid, x and y in [0, 0.95] (5 cm apart), on z = height + slope * x.
std::vector<Eigen::Vector3f> grid(double height, double slope) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      const double x = 0.05 * i, y = 0.05 * j;
      points.emplace_back(x, y, height + slope * x);
    }
  }
  return points;
}

std::vector<int> allIndices(const std::vector<Eigen::Vector3f>& points) {
  std::vector<int> indices(points.size());
  std::iota(indices.begin(), indices.end(), 0);
  return indices;
}

NormalPrior upPrior(NormalPrior::Kind kind, double max_deg, bool constrained) {
  NormalPrior prior;
  prior.kind = kind;
  prior.direction = Eigen::Vector3d::UnitZ();
  prior.max_angle_rad = max_deg * kDegree;
  prior.constrained = constrained;
  return prior;
}

TEST(PlaneFit, LeastSquaresThroughFourPointsOfAHorizontalPlane) {
  const std::vector<Eigen::Vector3f> points = {{0, 0, 2}, {1, 0, 2}, {0, 1, 2}, {1, 1, 2}};
  const PlaneFitResult fit = fitPlaneLeastSquares(points, allIndices(points));
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(std::abs(fit.plane.normal.z()), 1.0, 1e-12);
  // n.p + d = 0 at z = 2, whichever way the normal points.
  EXPECT_NEAR(fit.plane.offset, -2.0 * fit.plane.normal.z(), 1e-9);
  EXPECT_TRUE(fit.centroid.isApprox(Eigen::Vector3d(0.5, 0.5, 2.0), 1e-9));
  // The square root of the smallest eigenvalue: rounding leaves a few nanometres.
  EXPECT_NEAR(fit.residual_rms, 0.0, 1e-7);
  EXPECT_EQ(fit.inlier_count, 4);
  EXPECT_EQ(fit.point_count, 4);
}

TEST(PlaneFit, LeastSquaresOfATiltedPlaneHasItsNormal) {
  // z = 1 + 0.1 x: normal (-0.1, 0, 1) / sqrt(1.01), offset -1 / sqrt(1.01).
  const std::vector<Eigen::Vector3f> points = grid(1.0, 0.1);
  const PlaneFitResult fit = fitPlaneLeastSquares(points, allIndices(points));
  ASSERT_TRUE(fit.valid);
  const Plane plane = fit.plane.normal.z() > 0.0 ? fit.plane : fit.plane.flipped();
  const double norm = std::sqrt(1.01);
  EXPECT_NEAR(plane.normal.x(), -0.1 / norm, 1e-6);
  EXPECT_NEAR(plane.normal.y(), 0.0, 1e-6);
  EXPECT_NEAR(plane.normal.z(), 1.0 / norm, 1e-6);
  EXPECT_NEAR(plane.offset, -1.0 / norm, 1e-6);
  // The grid's centre, x = y = 0.475, z = 1.0475.
  EXPECT_TRUE(fit.centroid.isApprox(Eigen::Vector3d(0.475, 0.475, 1.0475), 1e-6));
}

TEST(PlaneFit, LeastSquaresNeedsThreePointsThatSpanAPlane) {
  const std::vector<Eigen::Vector3f> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(fitPlaneLeastSquares(two, allIndices(two)).valid);
  const std::vector<Eigen::Vector3f> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  EXPECT_FALSE(fitPlaneLeastSquares(line, allIndices(line)).valid);
}

TEST(PlaneFit, RobustFitKeepsThePlaneAndFlagsTheOutliers) {
  // 400 points on z = 0.5 and 100 half a metre above (a fifth of the surface): least median of
  // squares picks the plane, and with noise-free inliers the inlier band is the 4 mm floor.
  std::vector<Eigen::Vector3f> points = grid(0.5, 0.0);
  for (int i = 0; i < 100; ++i) points.emplace_back(0.01f * i, 0.3f, 1.0f);
  RobustPlaneFitter fitter;
  std::vector<std::uint8_t> flags;
  const PlaneFitResult fit = fitter.fit(points, allIndices(points), NormalPrior(), &flags);
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(std::abs(fit.plane.normal.z()), 1.0, 1e-9);
  EXPECT_NEAR(fit.plane.signedDistance(Eigen::Vector3d(0.2, 0.7, 0.5)), 0.0, 1e-6);
  EXPECT_EQ(fit.point_count, 500);
  EXPECT_EQ(fit.inlier_count, 400);
  ASSERT_EQ(flags.size(), 500u);
  EXPECT_EQ(std::accumulate(flags.begin(), flags.begin() + 400, 0), 400);
  EXPECT_EQ(std::accumulate(flags.begin() + 400, flags.end(), 0), 0);
  EXPECT_NEAR(fit.residual_rms, 0.0, 1e-6);
}

TEST(PlaneFit, ConstrainedTreadIsExactlyHorizontalAndReportsTheFreeTilt) {
  // z = 1 + 0.02 x, held horizontal: the plane is z = mean z = 1 + 0.02 * 0.475 = 1.0095, and the
  // free fit's tilt is atan(0.02).
  const std::vector<Eigen::Vector3f> points = grid(1.0, 0.02);
  RobustPlaneFitter fitter;
  const PlaneFitResult fit =
      fitter.fit(points, allIndices(points), upPrior(NormalPrior::Kind::kParallel, 15.0, true));
  ASSERT_TRUE(fit.valid);
  EXPECT_TRUE(fit.plane.normal.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_NEAR(fit.plane.offset, -1.0095, 1e-6);
  EXPECT_NEAR(fit.free_tilt_rad, std::atan(0.02), 1e-6);
  EXPECT_EQ(fit.inlier_count, 400);
}

TEST(PlaneFit, ConstrainedRiserIsExactlyVertical) {
  // The wall x = 2 + 0.01 z (z from 0 to 0.95, y across): perpendicular to up, its normal is
  // +-x and its plane passes the points' mean x, 2 + 0.01 * 0.475.
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) points.emplace_back(2.0 + 0.01 * 0.05 * i, 0.05 * j, 0.05 * i);
  }
  RobustPlaneFitter fitter;
  const PlaneFitResult fit = fitter.fit(points, allIndices(points),
                                        upPrior(NormalPrior::Kind::kPerpendicular, 15.0, true));
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(fit.plane.normal.z(), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(fit.plane.normal.x()), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(fit.plane.offset), 2.00475, 1e-5);
  EXPECT_NEAR(fit.free_tilt_rad, std::atan(0.01), 1e-5);
}

TEST(PlaneFit, UnconstrainedPriorRejectsAPlaneBeyondItsAngle) {
  // A 45-degree ramp with a tread prior of 15 degrees: every hypothesis breaks the prior, and
  // the least-squares fallback is the ramp itself, whose tilt the caller can then judge.
  const std::vector<Eigen::Vector3f> points = grid(0.0, 1.0);
  RobustPlaneFitter fitter;
  const NormalPrior prior = upPrior(NormalPrior::Kind::kParallel, 15.0, false);
  const PlaneFitResult fit = fitter.fit(points, allIndices(points), prior);
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(prior.tilt(fit.plane.normal), 45.0 * kDegree, 1e-6);
  EXPECT_FALSE(prior.accepts(fit.plane.normal));
}

TEST(PlaneFit, RobustFitNeedsThreePoints) {
  const std::vector<Eigen::Vector3f> points = {{0, 0, 0}, {1, 0, 0}};
  RobustPlaneFitter fitter;
  std::vector<std::uint8_t> flags = {7, 7, 7};
  const PlaneFitResult fit = fitter.fit(points, allIndices(points), NormalPrior(), &flags);
  EXPECT_FALSE(fit.valid);
  EXPECT_EQ(fit.point_count, 2);
  EXPECT_EQ(flags, std::vector<std::uint8_t>(2, 0));
}

TEST(PlaneFit, NormalPriorTiltAndAcceptance) {
  const Eigen::Vector3d ten_from_up(std::sin(10.0 * kDegree), 0.0, std::cos(10.0 * kDegree));
  const NormalPrior tread = upPrior(NormalPrior::Kind::kParallel, 15.0, false);
  EXPECT_NEAR(tread.tilt(ten_from_up), 10.0 * kDegree, 1e-9);
  EXPECT_NEAR(tread.tilt(-ten_from_up), 10.0 * kDegree, 1e-9);  // either way up
  EXPECT_TRUE(tread.accepts(ten_from_up));
  EXPECT_FALSE(upPrior(NormalPrior::Kind::kParallel, 5.0, false).accepts(ten_from_up));

  // A riser's normal 10 degrees above horizontal: 80 degrees from up.
  const Eigen::Vector3d ten_above_horizontal(std::cos(10.0 * kDegree), 0.0,
                                             std::sin(10.0 * kDegree));
  const NormalPrior riser = upPrior(NormalPrior::Kind::kPerpendicular, 15.0, false);
  EXPECT_NEAR(riser.tilt(ten_above_horizontal), 10.0 * kDegree, 1e-9);
  EXPECT_NEAR(riser.tilt(Eigen::Vector3d::UnitY()), 0.0, 1e-12);
  EXPECT_TRUE(riser.accepts(ten_above_horizontal));
  EXPECT_FALSE(
      upPrior(NormalPrior::Kind::kPerpendicular, 5.0, false).accepts(ten_above_horizontal));

  const NormalPrior none;
  EXPECT_DOUBLE_EQ(none.tilt(Eigen::Vector3d::UnitX()), 0.0);
  EXPECT_TRUE(none.accepts(Eigen::Vector3d::UnitX()));
}

TEST(PlaneFit, PlausibleOnlyDistrustsAWellDefinedFreeFitBeyondThePrior) {
  const NormalPrior tread = upPrior(NormalPrior::Kind::kParallel, 15.0, true);
  const Eigen::Vector3d view = Eigen::Vector3d(0.0, 1.0, -1.0).normalized();
  PlaneFitResult ramp;
  ramp.free_normal = Eigen::Vector3d(0.0, -1.0, 1.0).normalized();  // faces the camera
  ramp.free_tilt_rad = 45.0 * kDegree;
  ramp.free_flatness = 10.0;
  ramp.residual_rms = 0.02;
  ramp.free_residual_rms = 0.002;
  EXPECT_FALSE(ramp.plausible(tread, view));
  // Within the prior's angle it is plausible whatever the fits.
  PlaneFitResult level = ramp;
  level.free_tilt_rad = 10.0 * kDegree;
  EXPECT_TRUE(level.plausible(tread, view));
  // A noise-stretched free fit (flatness ~1) is not trusted.
  PlaneFitResult thin = ramp;
  thin.free_flatness = 1.2;
  EXPECT_TRUE(thin.plausible(tread, view));
  // Nor one that fits hardly better than the constrained plane.
  PlaneFitResult close = ramp;
  close.residual_rms = 0.0025;
  EXPECT_TRUE(close.plausible(tread, view));
  // Nor one whose normal is nearly perpendicular to the view (|cos| < 0.35).
  PlaneFitResult edge_on = ramp;
  edge_on.free_normal = Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_TRUE(edge_on.plausible(tread, view));
}

}  // namespace
}  // namespace stairnet
