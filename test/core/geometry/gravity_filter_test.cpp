#include "stairnet/geometry/gravity_filter.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace stairnet {
namespace {

TEST(GravityFilter, FirstReadingIsTakenAsIs) {
  GravityFilter filter(0.5);
  EXPECT_TRUE(filter.empty());
  EXPECT_FALSE(filter.freshAt(10.0, 1.0));
  ASSERT_TRUE(filter.add(Eigen::Vector3d(0.0, -9.8, 0.5), 10.0, "imu"));
  EXPECT_FALSE(filter.empty());
  EXPECT_EQ(filter.acceleration(), Eigen::Vector3d(0.0, -9.8, 0.5));
  EXPECT_EQ(filter.frame(), "imu");
  EXPECT_DOUBLE_EQ(filter.time(), 10.0);
}

TEST(GravityFilter, LowPassMovesByOneMinusExpOfDtOverTau) {
  GravityFilter filter(0.5);
  ASSERT_TRUE(filter.add(Eigen::Vector3d(0.0, 0.0, 10.0), 1.0, "imu"));
  // dt = 0.5 s = tau: alpha = 1 - e^-1 = 0.632121: z = 10 + 0.632121 * (8 - 10) = 8.735759.
  ASSERT_TRUE(filter.add(Eigen::Vector3d(2.0, 0.0, 8.0), 1.5, "imu"));
  const double alpha = 1.0 - std::exp(-1.0);
  EXPECT_NEAR(filter.acceleration().x(), 2.0 * alpha, 1e-12);
  EXPECT_NEAR(filter.acceleration().z(), 8.735759, 1e-6);
  // A reading at the same time (dt 0) or earlier (a jump back) does not move it.
  const Eigen::Vector3d held = filter.acceleration();
  ASSERT_TRUE(filter.add(Eigen::Vector3d(0.0, 9.0, 0.0), 1.5, "imu"));
  EXPECT_EQ(filter.acceleration(), held);
  ASSERT_TRUE(filter.add(Eigen::Vector3d(0.0, 9.0, 0.0), 1.2, "imu"));
  EXPECT_EQ(filter.acceleration(), held);
  EXPECT_DOUBLE_EQ(filter.time(), 1.2);
}

TEST(GravityFilter, ShakingAveragesOut) {
  // +-3 m/s^2 sideways at 100 Hz around 9.81 up, tau 0.5 s: after 2 s the sideways part is
  // within a few percent of the shake and up stays.
  GravityFilter filter(0.5);
  for (int i = 0; i <= 200; ++i) {
    const double shake = i % 2 == 0 ? 3.0 : -3.0;
    filter.add(Eigen::Vector3d(shake, 0.0, 9.81), 0.01 * i, "imu");
  }
  EXPECT_LT(std::abs(filter.acceleration().x()), 0.1);
  EXPECT_NEAR(filter.acceleration().z(), 9.81, 1e-9);
}

TEST(GravityFilter, FreeFallAndGarbageAreDropped) {
  GravityFilter filter(0.5);
  EXPECT_FALSE(filter.add(Eigen::Vector3d(0.0, 0.0, 0.5), 1.0, "imu"));  // below 1 m/s^2
  EXPECT_FALSE(
      filter.add(Eigen::Vector3d(0.0, std::numeric_limits<double>::quiet_NaN(), 9.8), 1.0, "imu"));
  EXPECT_TRUE(filter.empty());
  ASSERT_TRUE(filter.add(Eigen::Vector3d(0.0, 0.0, 9.8), 1.0, "imu"));
  EXPECT_FALSE(filter.add(Eigen::Vector3d(0.0, 0.0, 0.0), 1.1, "imu"));
  EXPECT_EQ(filter.acceleration(), Eigen::Vector3d(0.0, 0.0, 9.8));
  EXPECT_DOUBLE_EQ(filter.time(), 1.0);
}

TEST(GravityFilter, ANewFrameStartsOver) {
  GravityFilter filter(0.5);
  ASSERT_TRUE(filter.add(Eigen::Vector3d(0.0, 0.0, 9.8), 1.0, "imu_a"));
  ASSERT_TRUE(filter.add(Eigen::Vector3d(0.0, -9.8, 0.0), 1.01, "imu_b"));
  EXPECT_EQ(filter.acceleration(), Eigen::Vector3d(0.0, -9.8, 0.0));
  EXPECT_EQ(filter.frame(), "imu_b");
}

TEST(GravityFilter, FreshWithinMaxAgeEitherSide) {
  GravityFilter filter(0.5);
  ASSERT_TRUE(filter.add(Eigen::Vector3d(0.0, 0.0, 9.8), 100.0, "imu"));
  EXPECT_TRUE(filter.freshAt(100.9, 1.0));
  EXPECT_TRUE(filter.freshAt(99.1, 1.0));
  EXPECT_FALSE(filter.freshAt(101.5, 1.0));
  EXPECT_FALSE(filter.freshAt(98.5, 1.0));
}

TEST(GravityFilter, ATinyTimeConstantFollowsTheReadings) {
  // tau below 1 ms is taken as 1 ms: 10 ms later alpha = 1 - e^-10.
  GravityFilter filter(0.0);
  ASSERT_TRUE(filter.add(Eigen::Vector3d(0.0, 0.0, 10.0), 0.0, "imu"));
  ASSERT_TRUE(filter.add(Eigen::Vector3d(0.0, 5.0, 5.0), 0.01, "imu"));
  const double alpha = 1.0 - std::exp(-10.0);
  EXPECT_NEAR(filter.acceleration().y(), 5.0 * alpha, 1e-12);
  EXPECT_NEAR(filter.acceleration().z(), 10.0 - 5.0 * alpha, 1e-12);
}

}  // namespace
}  // namespace stairnet
