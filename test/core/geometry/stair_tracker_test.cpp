#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "stair_tracker_scenes.hpp"

namespace stairnet {
namespace {

using namespace test;  // stair_tracker_scenes.hpp

TEST(StairTracker, SteadierThanItsInputWithAStableIdWhileTheVisibleStepsShift) {
  const WorldStair stair;
  std::mt19937 rng(42);
  StairTracker tracker;
  const Eigen::Vector3d robot(0.0, 0.0, 0.4);
  std::vector<double> raw_rise, tracked_rise, raw_origin, tracked_origin_error;
  std::uint32_t id = 0;
  StairEstimate tracked;
  for (int frame = 0; frame < 60; ++frame) {
    // The robot walks closer: the lowest visible step moves up the flight every 15 frames.
    const int first = frame / 15;
    const StairEstimate detection = observe(stair, first, first + 2, 0.008, rng);
    const std::uint32_t associated = tracker.update(detection, 0.1 * frame, robot);
    ASSERT_NE(associated, 0u) << "frame " << frame;
    if (frame == 0) id = associated;
    EXPECT_EQ(associated, id) << "frame " << frame;
    const bool reported = tracker.tracked(tracked, robot);
    EXPECT_EQ(reported, frame + 1 >= tracker.params().min_hits);
    if (!reported || frame < 10) continue;
    EXPECT_EQ(tracked.stair_id, id);
    raw_rise.push_back(detection.mean_rise);
    tracked_rise.push_back(tracked.mean_rise);
    // Step 0 of the track is the lowest step ever seen (lattice 0).
    tracked_origin_error.push_back((tracked.stair_pose.translation() - stair.nosing(0)).norm());
  }
  EXPECT_EQ(tracker.trackCount(), 1u);
  // Steadier out than in, and close to the truth.
  EXPECT_LT(standardDeviation(tracked_rise), 0.35 * standardDeviation(raw_rise));
  EXPECT_NEAR(tracked.mean_rise, stair.rise, 0.004);
  EXPECT_NEAR(tracked.mean_run, stair.run, 0.004);
  EXPECT_NEAR(tracked.width, stair.width, 0.01);
  for (double error : tracked_origin_error) EXPECT_LT(error, 0.02);
  // Every step seen (lattice 0 .. 5) is in the tracked model, in walking (climbing) order.
  ASSERT_EQ(tracked.step_count, 6);
  for (int k = 0; k < 6; ++k) {
    const StairStepEstimate& step = tracked.steps[static_cast<std::size_t>(k)];
    EXPECT_NEAR((step.nosingCentre() - stair.nosing(k)).norm(), 0.0, 0.03) << "step " << k;
    EXPECT_NEAR(step.rise, stair.rise, 0.01) << "step " << k;
  }
  EXPECT_NEAR(tracked.climbDirection().dot(stair.climb()), 1.0, 1e-3);
  EXPECT_NEAR(tracked.distance_to_first_step, stair.climb().dot(stair.nosing(0) - robot), 0.02);
}

TEST(StairTracker, AStepSeenInOneDetectionOnlyIsNotReported) {
  const WorldStair stair;
  std::mt19937 rng(31);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  for (int frame = 0; frame < 8; ++frame) {
    // Frame 3 also reports a step below the flight (the floor labelled tread fits the lattice).
    const int first = frame == 3 ? -1 : 0;
    tracker.update(observe(stair, first, 2, 0.003, rng), 0.1 * frame, robot);
  }
  StairEstimate tracked;
  ASSERT_TRUE(tracker.tracked(tracked, robot));
  EXPECT_EQ(tracked.step_count, 3);
  EXPECT_LT((tracked.stair_pose.translation() - stair.nosing(0)).norm(), 0.02);
}

// Close to a stair the floor in front of it may be labelled tread in a few frames in a row: a
// "step" at floor height, without a riser below it and so without a rise. It is not the first
// step; a real bottom step whose riser was seen (its rise cut by the image border) is.
TEST(StairTracker, TheFloorInFrontOfTheFlightIsNoStep) {
  const WorldStair stair;
  for (const bool riser_seen : {false, true}) {
    std::mt19937 rng(41);
    StairTracker tracker;
    const Eigen::Vector3d robot = stair.nosing(0) - 1.0 * stair.climb();
    for (int frame = 0; frame < 10; ++frame) {
      const bool floor_as_step = frame == 5 || frame == 6;
      StairEstimate detection = observe(stair, floor_as_step ? -1 : 0, 2, 0.003, rng);
      for (StairStepEstimate& step : detection.steps) step.has_riser = true;
      if (floor_as_step) {
        StairStepEstimate& floor = detection.steps.front();
        floor.rise = floor.rise_stddev = kNotEstimated;
        floor.has_riser = riser_seen;
      }
      tracker.update(detection, 0.1 * frame, robot);
    }
    StairEstimate tracked;
    ASSERT_TRUE(tracker.tracked(tracked, robot));
    const int first = riser_seen ? -1 : 0;
    EXPECT_EQ(tracked.step_count, 3 - first) << "riser seen: " << riser_seen;
    EXPECT_LT((tracked.stair_pose.translation() - stair.nosing(first)).norm(), 0.02);
    EXPECT_NEAR(tracked.distance_to_first_step, 1.0 + first * stair.run, 0.02);
    for (const StairStepEstimate& step : tracked.steps) {
      if (riser_seen && &step == &tracked.steps.front()) continue;  // its rise never measured
      EXPECT_TRUE(std::isfinite(step.rise)) << "step " << step.index;
    }
  }
}

// Close to a stair the lowest visible step's rise is often measured to a half-seen surface
// (0.07-0.10 m for a 0.17 m rise): such rises do not enter that step's own rise.
TEST(StairTracker, AStepsRiseFarOffTheStairsIsNotFused) {
  const WorldStair stair;
  std::mt19937 rng(43);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  for (int frame = 0; frame < 12; ++frame) {
    StairEstimate detection = observe(stair, 0, 2, 0.003, rng);
    if (frame % 2 == 1) detection.steps.front().rise = 0.5 * stair.rise;
    tracker.update(detection, 0.1 * frame, robot);
  }
  StairEstimate tracked;
  ASSERT_TRUE(tracker.tracked(tracked, robot));
  ASSERT_EQ(tracked.step_count, 3);
  for (const StairStepEstimate& step : tracked.steps) {
    EXPECT_NEAR(step.rise, stair.rise, 0.01) << "step " << step.index;
    // Consistent with the published nosings' spacing (the lattice's mean rise).
    EXPECT_NEAR(step.rise, tracked.mean_rise, 0.01) << "step " << step.index;
  }
}

TEST(StairTracker, DropsAnOutlierFrame) {
  const WorldStair stair;
  std::mt19937 rng(5);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  for (int frame = 0; frame < 10; ++frame) {
    tracker.update(observe(stair, 0, 3, 0.004, rng), 0.1 * frame, robot);
  }
  StairEstimate before;
  ASSERT_TRUE(tracker.tracked(before, robot));
  StairEstimate wrong = observe(stair, 0, 3, 0.004, rng);
  wrong.mean_rise += 0.08;  // a mis-segmented frame
  for (StairStepEstimate& step : wrong.steps) step.rise += 0.08;
  tracker.update(wrong, 1.0, robot);
  StairEstimate after;
  ASSERT_TRUE(tracker.tracked(after, robot));
  EXPECT_EQ(after.stair_id, before.stair_id);
  EXPECT_NEAR(after.mean_rise, before.mean_rise, 1e-9);
  EXPECT_NEAR(after.steps[1].rise, before.steps[1].rise, 1e-9);
}

TEST(StairTracker, DescendingWalkingOrderStartsAtTheTop) {
  const WorldStair stair;
  std::mt19937 rng(11);
  StairTracker tracker;
  const Eigen::Vector3d robot = stair.nosing(6) + 1.0 * stair.climb();
  for (int frame = 0; frame < 4; ++frame) {
    StairEstimate e = observe(stair, 2, 5, 0.004, rng);
    e.direction = StairDirection::kDescending;
    tracker.update(e, 0.1 * frame, robot);
  }
  StairEstimate tracked;
  ASSERT_TRUE(tracker.tracked(tracked, robot));
  EXPECT_EQ(tracked.direction, StairDirection::kDescending);
  EXPECT_NEAR((tracked.stair_pose.translation() - stair.nosing(5)).norm(), 0.0, 0.02);
  EXPECT_NEAR(tracked.distance_to_first_step, 1.0 + stair.run, 0.02);
  EXPECT_NEAR(tracked.steps.back().nosingCentre().z(), stair.nosing(2).z(), 0.02);
}

}  // namespace
}  // namespace stairnet
