// dropFarStepsWithNosingOutOfView: an ascending flight's far riser-only step is kept only when
// its nosing, one typical rise above the step below, projects into the image. Hand-built
// flights in front of a camera whose optical frame is the target frame (x right, y down, z
// forward), 0.1 m above the first nosing; 640 x 240 pixels, f = 500, principal point (320, 120).

#include <cmath>

#include <gtest/gtest.h>

#include "stairnet/geometry/nosing_view.hpp"

namespace stairnet {
namespace {

PinholeIntrinsics camera(int height) {
  PinholeIntrinsics k;
  k.fx = k.fy = 500.0;
  k.cx = 320.0;
  k.cy = 0.5 * height;
  k.width = 640;
  k.height = height;
  return k;
}

constexpr double kRise = 0.17;
constexpr double kRun = 0.28;

// Nosings 0.3 m ahead and every run farther, kRise apart; the last step's riser seen up to
// `last_height` (its cut, taken for its top edge), by its riser alone unless last_tread.
StairEstimate flight(StairDirection direction, double last_height, bool last_tread) {
  StairEstimate e;
  e.detected = true;
  e.direction = direction;
  e.mean_rise = kRise;
  e.mean_run = kRun;
  Eigen::Matrix3d axes;
  axes.col(0) = Eigen::Vector3d::UnitZ();   // climbing: forward
  axes.col(2) = -Eigen::Vector3d::UnitY();  // up
  axes.col(1) = axes.col(2).cross(axes.col(0));
  e.stair_pose.linear() = axes;
  e.stair_pose.translation() = Eigen::Vector3d(0.0, 0.1, 0.3);
  for (int i = 0; i < 3; ++i) {
    StairStepEstimate s;
    s.index = i;
    s.height = i == 2 ? last_height : i * kRise;
    s.nosing_x = i * kRun;
    s.has_riser = true;
    s.riser_height = i == 2 ? last_height - kRise : kRise;
    s.has_tread = i == 0 || (i == 2 && last_tread);
    s.riser_point_count = 100 * (i + 1);
    s.nosing_start = e.stair_pose * Eigen::Vector3d(s.nosing_x, -0.4, s.height);
    s.nosing_end = e.stair_pose * Eigen::Vector3d(s.nosing_x, 0.4, s.height);
    e.steps.push_back(s);
    e.riser_point_count += s.riser_point_count;
  }
  e.step_count = 3;
  return e;
}

TEST(NosingView, SegmentInViewWhenASampleProjectsInsideTheMargin) {
  const PinholeIntrinsics k = camera(240);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  // v = 120 + 500 y / z: y = -0.2 at z = 1 is v = 20, y = -0.3 is v = -30.
  EXPECT_TRUE(segmentInView(k, identity, {-0.1, -0.2, 1.0}, {0.1, -0.2, 1.0}, 2.0));
  EXPECT_FALSE(segmentInView(k, identity, {-0.1, -0.3, 1.0}, {0.1, -0.3, 1.0}, 2.0));
  // v = 1: inside the image, not 2 pixels inside its border.
  EXPECT_FALSE(segmentInView(k, identity, {-0.1, -0.238, 1.0}, {0.1, -0.238, 1.0}, 2.0));
  // Behind the camera.
  EXPECT_FALSE(segmentInView(k, identity, {-0.1, 0.0, -1.0}, {0.1, 0.0, -1.0}, 2.0));
  // Only one end inside: one sample suffices.
  EXPECT_TRUE(segmentInView(k, identity, {-5.0, 0.0, 1.0}, {0.0, 0.0, 1.0}, 2.0));
}

TEST(NosingView, FarRiserWhoseNosingIsAboveTheImageIsDropped) {
  // The last nosing, predicted at 0.34 m, 0.86 m ahead: 0.24 m above the camera, v = -20; its
  // riser's cut at 0.28 m (v = 15) is in view.
  StairEstimate e = flight(StairDirection::kAscending, 0.28, false);
  EXPECT_EQ(dropFarStepsWithNosingOutOfView(camera(240), Eigen::Isometry3d::Identity(), e), 1);
  EXPECT_EQ(e.step_count, 2);
  ASSERT_EQ(e.steps.size(), 2u);
  EXPECT_EQ(e.riser_point_count, 300);
}

TEST(NosingView, StepsWhoseNosingCanBeSeenStay) {
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  // A taller image (v = 120 - 140 + 120 = 100 there): the nosing is in view.
  StairEstimate taller = flight(StairDirection::kAscending, 0.28, false);
  EXPECT_EQ(dropFarStepsWithNosingOutOfView(camera(480), identity, taller), 0);
  EXPECT_EQ(taller.step_count, 3);
  // Its tread seen: the step is there whatever its nosing.
  StairEstimate tread = flight(StairDirection::kAscending, 0.28, true);
  EXPECT_EQ(dropFarStepsWithNosingOutOfView(camera(240), identity, tread), 0);
  // A riser whose top the estimator found cut by the border (NaN height): its judgement stands.
  StairEstimate cut = flight(StairDirection::kAscending, 0.28, false);
  cut.steps.back().riser_height = kNotEstimated;
  EXPECT_EQ(dropFarStepsWithNosingOutOfView(camera(240), identity, cut), 0);
  // A descending flight's far steps lie below the view's top.
  StairEstimate descending = flight(StairDirection::kDescending, 0.28, false);
  EXPECT_EQ(dropFarStepsWithNosingOutOfView(camera(240), identity, descending), 0);
  EXPECT_EQ(descending.step_count, 3);
}

TEST(NosingView, OnlyTheFarEndIsTrimmedAndTwoStepsRemain) {
  // The middle step (riser only, nosing v = 120 + 500 (0.1 - 0.17) / 0.58 = 60) stays in view,
  // so the trimming stops there.
  StairEstimate e = flight(StairDirection::kAscending, 0.28, false);
  EXPECT_EQ(dropFarStepsWithNosingOutOfView(camera(240), Eigen::Isometry3d::Identity(), e), 1);
  EXPECT_EQ(e.steps.back().index, 1);
  EXPECT_DOUBLE_EQ(e.steps.back().height, kRise);
}

}  // namespace
}  // namespace stairnet
