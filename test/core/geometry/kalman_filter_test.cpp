#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "stairnet/geometry/kalman_filter.hpp"

namespace stairnet {
namespace {

TEST(ScalarKalman, FusesByInverseVariance) {
  ScalarKalman filter;
  filter.update(2.0, 4.0);  // first measurement initialises
  EXPECT_DOUBLE_EQ(filter.mean, 2.0);
  EXPECT_DOUBLE_EQ(filter.variance, 4.0);
  filter.update(5.0, 2.0);  // (2/4 + 5/2) / (1/4 + 1/2) = 4, variance 1 / 0.75
  EXPECT_NEAR(filter.mean, 4.0, 1e-12);
  EXPECT_NEAR(filter.variance, 4.0 / 3.0, 1e-12);
  filter.predict(0.5, 2.0);
  EXPECT_NEAR(filter.variance, 4.0 / 3.0 + 1.0, 1e-12);
  EXPECT_NEAR(filter.normalisedInnovation(4.0 + 3.0, 2.0 / 3.0), 3.0 / std::sqrt(3.0), 1e-12);
}

TEST(ScalarKalman, PersistentOutliersPullByABoundedStep) {
  ScalarKalman filter;
  filter.reset(0.16, 1e-6);  // a settled rise: 1 mm
  // 4 sigma gate, 3 rejections: the first three far measurements are dropped...
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(filter.gatedUpdate(0.08, 1.6e-5, 4.0, 3));
  EXPECT_DOUBLE_EQ(filter.mean, 0.16);
  // ... the next is fused as if it lay on the gate: innovation^2 / 16 = 4e-4 total variance,
  // gain 1e-6 / 4e-4, step 0.08 * 0.0025 = 0.2 mm (a plain update would move 0.16 / 17 = 4.7 mm).
  EXPECT_TRUE(filter.gatedUpdate(0.08, 1.6e-5, 4.0, 3));
  EXPECT_NEAR(filter.mean, 0.16 - 0.08 * 1e-6 / 4e-4, 1e-9);
  // A filter that had it wrong still gets there: measurements at 0.17 with 4 mm noise, the
  // filter's variance growing as a tracked stair's does between frames.
  ScalarKalman wrong;
  wrong.reset(0.13, 4e-6);
  int frames = 0;
  while (std::abs(wrong.mean - 0.17) > 0.005 && frames < 100) {
    wrong.predict(1e-6, 0.1);
    const double before = wrong.mean;
    wrong.gatedUpdate(0.17, 1.6e-5, 4.0, 3);
    EXPECT_LT(std::abs(wrong.mean - before), 0.01) << "frame " << frames;
    ++frames;
  }
  EXPECT_LT(frames, 30);
}

TEST(PlanarKalman, UpdatesOnlyAlongTheMeasuredDirection) {
  PlanarKalman filter;
  filter.reset(Eigen::Vector2d(1.0, 1.0), 1.0);
  filter.updateAlong(Eigen::Vector2d::UnitX(), 3.0, 1.0);
  EXPECT_NEAR(filter.mean.x(), 2.0, 1e-12);
  EXPECT_NEAR(filter.mean.y(), 1.0, 1e-12);
  EXPECT_NEAR(filter.covariance(0, 0), 0.5, 1e-12);
  EXPECT_NEAR(filter.covariance(1, 1), 1.0, 1e-12);
  EXPECT_NEAR(filter.covariance(0, 1), 0.0, 1e-12);
}

TEST(ScalarKalman, IgnoresNonFiniteValuesAndNonPositiveVariances) {
  ScalarKalman filter;
  filter.update(std::numeric_limits<double>::quiet_NaN(), 1.0);
  filter.update(1.0, 0.0);
  EXPECT_FALSE(filter.initialised);
  EXPECT_FALSE(filter.gatedUpdate(1.0, -1.0, 4.0, 3));
  filter.update(1.0, 1.0);
  filter.update(std::numeric_limits<double>::infinity(), 1.0);
  EXPECT_DOUBLE_EQ(filter.mean, 1.0);
  EXPECT_DOUBLE_EQ(filter.variance, 1.0);
  // Prediction before the first measurement leaves it uninitialised.
  ScalarKalman fresh;
  fresh.predict(1.0, 1.0);
  EXPECT_DOUBLE_EQ(fresh.variance, 0.0);
  EXPECT_DOUBLE_EQ(fresh.normalisedInnovation(5.0, 1.0), 0.0);
}

TEST(ScalarKalman, AnAcceptedMeasurementResetsTheRejectionCount) {
  ScalarKalman filter;
  filter.reset(0.0, 1.0);
  // 10 is 10 / sqrt(1 + 1) = 7.1 sigma off: rejected; 1 is 0.7 sigma off: fused.
  EXPECT_FALSE(filter.gatedUpdate(10.0, 1.0, 4.0, 3));
  EXPECT_FALSE(filter.gatedUpdate(10.0, 1.0, 4.0, 3));
  EXPECT_EQ(filter.rejected_in_row, 2);
  EXPECT_TRUE(filter.gatedUpdate(1.0, 1.0, 4.0, 3));
  EXPECT_EQ(filter.rejected_in_row, 0);
  EXPECT_DOUBLE_EQ(filter.mean, 0.5);
  EXPECT_DOUBLE_EQ(filter.variance, 0.5);
}

TEST(PlanarKalman, ADiagonalDirectionCouplesTheAxes) {
  // Measuring (x + y) / sqrt(2) = sqrt(2) * 2 from mean (1, 1), covariance I, noise 1: the
  // innovation sqrt(2) splits evenly, gain (1, 1) / (2 sqrt(2)), mean (1.5, 1.5).
  PlanarKalman filter;
  filter.reset(Eigen::Vector2d(1.0, 1.0), 1.0);
  const Eigen::Vector2d diagonal = Eigen::Vector2d(1.0, 1.0).normalized();
  filter.updateAlong(diagonal, 2.0 * std::sqrt(2.0), 1.0);
  EXPECT_NEAR(filter.mean.x(), 1.5, 1e-12);
  EXPECT_NEAR(filter.mean.y(), 1.5, 1e-12);
  // Covariance I - d d^T / 2: 0.75 on the diagonal, -0.25 off it.
  EXPECT_NEAR(filter.covariance(0, 0), 0.75, 1e-12);
  EXPECT_NEAR(filter.covariance(0, 1), -0.25, 1e-12);
  EXPECT_NEAR(filter.varianceAlong(diagonal), 0.5, 1e-12);
  // Before a reset it ignores measurements.
  PlanarKalman fresh;
  fresh.updateAlong(diagonal, 1.0, 1.0);
  EXPECT_FALSE(fresh.initialised);
  EXPECT_TRUE(fresh.mean.isZero());
}

}  // namespace
}  // namespace stairnet
