#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "stair_model_scenarios.hpp"

namespace stairnet {
namespace {

using test::Result;
using test::run;
using test::Scenario;
using test::TestStair;

constexpr double kDeg = M_PI / 180.0;

using test::ascendingFront;
using test::descendingFromLanding;

TEST(StairModel, AscendingFrontalExact) {
  const Scenario s = ascendingFront();
  const Result r = run(s);
  const StairEstimate& e = r.estimate;
  ASSERT_TRUE(e.detected);
  EXPECT_EQ(e.direction, StairDirection::kAscending);
  EXPECT_EQ(e.step_count, s.stair.steps);
  EXPECT_NEAR(e.mean_rise, s.stair.rise, 0.003);
  EXPECT_NEAR(e.mean_run, s.stair.run, 0.003);
  EXPECT_NEAR(e.width, s.stair.width, 0.01);
  // Origin at step 1's nosing centre, x up the flight, z up.
  EXPECT_NEAR(e.stair_pose.translation().norm(), 0.0, 0.005);
  EXPECT_NEAR(e.climbDirection().dot(Eigen::Vector3d::UnitX()), 1.0, 1e-4);
  EXPECT_NEAR(e.up().dot(Eigen::Vector3d::UnitZ()), 1.0, 1e-9);
  EXPECT_NEAR(e.distance_to_first_step, 0.0, 0.005);
}

TEST(StairModel, DescendingFromLanding) {
  const Scenario s = descendingFromLanding();
  const Result r = run(s);
  const StairEstimate& e = r.estimate;
  ASSERT_TRUE(e.detected);
  EXPECT_EQ(e.direction, StairDirection::kDescending);
  EXPECT_EQ(e.step_count, s.stair.steps);
  EXPECT_NEAR(e.mean_rise, s.stair.rise, 0.003);
  EXPECT_NEAR(e.mean_run, s.stair.run, 0.005);
  // Origin at the landing's nosing (the first the robot meets), x still up the flight.
  const Eigen::Vector3d top(s.stair.nosingX(s.stair.steps), 0.0,
                            s.stair.treadHeight(s.stair.steps));
  EXPECT_NEAR((e.stair_pose.translation() - top).norm(), 0.0, 0.01);
  EXPECT_NEAR(e.climbDirection().dot(Eigen::Vector3d::UnitX()), 1.0, 1e-4);
}

TEST(StairModel, YawedNoisyAscending) {
  Scenario s;
  s.noise_k = 2.0;
  s.outliers = 0.01;
  const double yaw = 30.0 * kDeg;
  const Eigen::Vector3d eye(-1.8 * std::cos(yaw), -1.8 * std::sin(yaw), 0.8);
  s.stair_from_camera = test::cameraLookingAt(eye, Eigen::Vector3d(0.5, 0.0, 0.0));
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_NEAR(r.estimate.mean_rise, s.stair.rise, 0.005);
  EXPECT_NEAR(r.estimate.mean_run, s.stair.run, 0.005);
}

TEST(StairModel, YawedDescendingNoisy) {
  Scenario s = descendingFromLanding(1.2, 0.9);
  s.noise_k = 2.0;
  s.outliers = 0.01;
  const double top_x = s.stair.nosingX(s.stair.steps);
  const double top_z = s.stair.treadHeight(s.stair.steps);
  const double yaw = 25.0 * kDeg;
  const Eigen::Vector3d eye(top_x + 1.2 * std::cos(yaw), 1.2 * std::sin(yaw), top_z + 0.9);
  s.stair_from_camera = test::cameraLookingAt(eye, Eigen::Vector3d(0.0, 0.0, -0.2));
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.direction, StairDirection::kDescending);
  EXPECT_NEAR(r.estimate.mean_rise, s.stair.rise, 0.005);
  EXPECT_NEAR(r.estimate.mean_run, s.stair.run, 0.008);
}

TEST(StairModel, Stride2) {
  Scenario s = ascendingFront();
  s.stride = 2;
  s.noise_k = 2.0;
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, s.stair.steps);
  EXPECT_NEAR(r.estimate.mean_rise, s.stair.rise, 0.005);
  EXPECT_NEAR(r.estimate.mean_run, s.stair.run, 0.008);
}

// Nosing lines from the image move the nosings onto the lines; the result must stay exact.
TEST(StairModel, WithLines) {
  Scenario s = descendingFromLanding();
  s.with_lines = true;
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  int from_lines = 0;
  for (const StairStepEstimate& step : r.estimate.steps) from_lines += step.nosing_from_line;
  EXPECT_GE(from_lines, 2);
  EXPECT_NEAR(r.estimate.mean_rise, s.stair.rise, 0.003);
  EXPECT_NEAR(r.estimate.mean_run, s.stair.run, 0.005);
}

// Per step: rise, run and the nosing line in 3D, planes with their normals' conventions.
TEST(StairModel, StepsCarryPlanesAndNosings) {
  const Scenario s = ascendingFront();
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  ASSERT_EQ(r.estimate.steps.size(), static_cast<std::size_t>(s.stair.steps));
  for (const StairStepEstimate& step : r.estimate.steps) {
    const int k = step.index + 1;
    const Eigen::Vector3d centre = step.nosingCentre();
    EXPECT_NEAR(centre.x(), s.stair.nosingX(k), 0.005) << "step " << k;
    EXPECT_NEAR(centre.z(), s.stair.treadHeight(k), 0.003) << "step " << k;
    EXPECT_NEAR((step.nosing_end - step.nosing_start).norm(), s.stair.width, 0.02);
    EXPECT_GT(step.nosing_end.y(), step.nosing_start.y());  // start on the right (-y)
    ASSERT_TRUE(step.has_tread);
    EXPECT_NEAR(step.tread_plane.normal.z(), 1.0, 1e-9);
    EXPECT_NEAR(step.tread_plane.signedDistance(centre), 0.0, 0.003);
    if (step.has_riser) {
      EXPECT_NEAR(step.riser_plane.normal.x(), -1.0, 1e-3);  // towards the robot
      EXPECT_NEAR(step.riser_plane.signedDistance(centre), 0.0, 0.005);
    }
    if (k < s.stair.steps) {
      EXPECT_NEAR(step.run, s.stair.run, 0.005);
    }
    if (std::isfinite(step.rise)) {
      EXPECT_NEAR(step.rise, s.stair.rise, 0.005);
      EXPECT_GT(step.rise_stddev, 0.0);
    }
  }
  EXPECT_GT(r.estimate.confidence, 0.5);
  EXPECT_LE(r.estimate.confidence, 1.0);
}

// Without gravity up comes from the treads: the geometry is the same, flagged not aligned.
TEST(StairModel, UpFromTheTreadsWithoutGravity) {
  const Scenario s = ascendingFront(1.8, 1.1);
  const PinholeIntrinsics k = test::testIntrinsics();
  test::RenderedStair rendered;
  test::renderTestStair(s.stair, s.stair_from_camera, k, rendered);
  paintStrays(s, k, rendered);
  paintSpill(s, k, rendered);
  if (s.risers_unlabelled) rendered.class_mask.setTo(kBackground, rendered.class_mask == kRiser);
  test::addDepthNoise(rendered.depth, 1.0, 0.0, 3);
  SurfaceClouds clouds;
  test::buildTestClouds(rendered, k, 1, clouds);
  StairObservation observation;
  observation.clouds = &clouds;
  observation.intrinsics = k;
  // The camera's own optical frame; the hint is its +y (down for a level camera).
  observation.target_from_camera = Eigen::Isometry3d::Identity();
  observation.gravity = Eigen::Vector3d::UnitY();
  observation.gravity_aligned = false;
  StairModelEstimator estimator;
  StairEstimate e;
  estimator.estimate(observation, e);
  ASSERT_TRUE(e.detected);
  EXPECT_FALSE(e.gravity_aligned);
  EXPECT_EQ(e.step_count, s.stair.steps);
  EXPECT_NEAR(e.mean_rise, s.stair.rise, 0.005);
  EXPECT_NEAR(e.mean_run, s.stair.run, 0.006);
  const Eigen::Vector3d true_up =
      s.stair_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_GT(e.up().dot(true_up), std::cos(1.0 * kDeg));
}

// transformEstimate moves every 3D field and keeps the lengths.
TEST(StairModel, TransformEstimateRoundTrip) {
  const Scenario s = ascendingFront();
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  const Eigen::Isometry3d odom_from_base =
      Eigen::Translation3d(2.0, -1.0, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  const StairEstimate moved = transformEstimate(r.estimate, odom_from_base);
  EXPECT_DOUBLE_EQ(moved.mean_rise, r.estimate.mean_rise);
  const StairEstimate back = transformEstimate(moved, odom_from_base.inverse());
  EXPECT_NEAR((back.stair_pose.matrix() - r.estimate.stair_pose.matrix()).norm(), 0.0, 1e-9);
  for (std::size_t i = 0; i < back.steps.size(); ++i) {
    const StairStepEstimate& a = back.steps[i];
    const StairStepEstimate& b = r.estimate.steps[i];
    EXPECT_NEAR((a.nosing_start - b.nosing_start).norm(), 0.0, 1e-9);
    EXPECT_NEAR((a.tread_plane.coefficients() - b.tread_plane.coefficients()).norm(), 0.0, 1e-9);
    // A point of the tread stays on the moved plane.
    EXPECT_NEAR(moved.steps[i].tread_plane.signedDistance(odom_from_base * b.nosing_start), 0.0,
                1e-9);
  }
}

TEST(StairModel, NamesBadInput) {
  StairModelEstimator estimator;
  StairEstimate e;
  StairObservation observation;
  EXPECT_THROW(estimator.estimate(observation, e), std::invalid_argument);
  SurfaceClouds clouds;
  clouds.tread.points.resize(3);
  clouds.tread_pixels.resize(2);
  observation.clouds = &clouds;
  observation.intrinsics = test::testIntrinsics();
  try {
    estimator.estimate(observation, e);
    FAIL() << "mismatched cloud accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("tread cloud has 3 points but 2 pixels"),
              std::string::npos)
        << error.what();
  }
  clouds.tread_pixels.resize(3);
  observation.gravity = Eigen::Vector3d::Zero();
  EXPECT_THROW(estimator.estimate(observation, e), std::invalid_argument);
}

// Nothing to see: no stair, no exception.
TEST(StairModel, EmptyCloudsAreNotAStair) {
  SurfaceClouds clouds;
  StairObservation observation;
  observation.clouds = &clouds;
  observation.intrinsics = test::testIntrinsics();
  StairModelEstimator estimator;
  StairEstimate e;
  estimator.estimate(observation, e);
  EXPECT_FALSE(e.detected);
  EXPECT_EQ(e.step_count, 0);
  EXPECT_TRUE(e.steps.empty());
}

TEST(StairModel, RejectsHalfMetreRise) {
  Scenario s = ascendingFront(2.0, 2.2);
  s.stair.rise = 0.5;
  const Result r = run(s);
  EXPECT_FALSE(r.estimate.detected);
}

}  // namespace
}  // namespace stairnet
