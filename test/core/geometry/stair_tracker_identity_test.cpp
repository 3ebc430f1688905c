// StairTracker's tracks and ids: timeouts, other stairs, duplicates, re-anchored tracks that
// take over a stair's id.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "stair_tracker_scenes.hpp"

namespace stairnet {
namespace {

constexpr double kPi = 3.14159265358979323846;

using namespace test;  // stair_tracker_scenes.hpp

TEST(StairTracker, ForgetsAfterTheTimeoutAndStartsANewId) {
  const WorldStair stair;
  std::mt19937 rng(3);
  StairTrackerParams params;
  params.timeout_s = 1.0;
  StairTracker tracker(params);
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  StairEstimate tracked;
  std::uint32_t id = 0;
  for (int frame = 0; frame < 5; ++frame) {
    id = tracker.update(observe(stair, 1, 3, 0.005, rng), 0.1 * frame, robot);
  }
  ASSERT_TRUE(tracker.tracked(tracked, robot));
  // Frames without a detection keep the track until the timeout.
  const StairEstimate nothing;
  tracker.update(nothing, 0.4 + 0.9, robot);
  EXPECT_TRUE(tracker.tracked(tracked, robot));
  EXPECT_EQ(tracked.stair_id, id);
  tracker.update(nothing, 0.4 + 1.1, robot);
  EXPECT_FALSE(tracker.tracked(tracked, robot));
  EXPECT_FALSE(tracked.detected);
  EXPECT_EQ(tracker.trackCount(), 0u);
  const std::uint32_t next = tracker.update(observe(stair, 1, 3, 0.005, rng), 2.0, robot);
  EXPECT_NE(next, 0u);
  EXPECT_NE(next, id);
}

TEST(StairTracker, AnotherStairGetsAnotherTrack) {
  const WorldStair first;
  WorldStair second = first;
  second.origin += 4.0 * first.lateral();  // beside the first
  WorldStair turned = first;
  turned.yaw += kPi / 2.0;  // same place, climbing another way
  std::mt19937 rng(9);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  const std::uint32_t a = tracker.update(observe(first, 0, 2, 0.005, rng), 0.0, robot);
  const std::uint32_t b = tracker.update(observe(second, 0, 2, 0.005, rng), 0.1, robot);
  const std::uint32_t c = tracker.update(observe(turned, 0, 2, 0.005, rng), 0.2, robot);
  const std::uint32_t a_again = tracker.update(observe(first, 2, 4, 0.005, rng), 0.3, robot);
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(b, c);
  EXPECT_EQ(a_again, a);
  EXPECT_EQ(tracker.trackCount(), 3u);
}

TEST(StairTracker, AYoungSecondTrackDoesNotTakeOverThePublishedStair) {
  const WorldStair established;
  WorldStair duplicate = established;
  duplicate.origin += 4.0 * established.lateral();
  std::mt19937 rng(11);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  std::uint32_t established_id = 0;
  for (int frame = 0; frame < 6; ++frame) {
    established_id = tracker.update(observe(established, 0, 3, 0.005, rng), 0.1 * frame, robot);
  }
  StairEstimate tracked;
  // The second stair is confirmed (two hits) and is the most recently updated: the stair with
  // more detections, seen as recently, stays the published one.
  for (int frame = 6; frame < 10; ++frame) {
    const WorldStair& seen = frame % 2 == 0 ? duplicate : established;
    tracker.update(observe(seen, 0, 3, 0.005, rng), 0.1 * frame, robot);
    if (frame >= 8) {
      ASSERT_TRUE(tracker.tracked(tracked, robot));
      EXPECT_EQ(tracked.stair_id, established_id) << "frame " << frame;
    }
  }
  // Once the established stair is no longer seen, the other one is published.
  for (int frame = 10; frame < 20; ++frame) {
    tracker.update(observe(duplicate, 0, 3, 0.005, rng), 0.1 * frame, robot);
  }
  ASSERT_TRUE(tracker.tracked(tracked, robot));
  EXPECT_NE(tracked.stair_id, established_id);
}

TEST(StairTracker, AStairFirstSeenWrongKeepsItsIdWhenTheBetterEstimateReplacesIt) {
  const WorldStair stair;
  const WorldStair first_guess = halfAStepOff(stair);
  std::mt19937 rng(21);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  StairEstimate tracked;
  std::uint32_t id = 0;
  for (int frame = 0; frame < 4; ++frame) {
    id = tracker.update(observe(first_guess, 0, 2, 0.003, rng), 0.1 * frame, robot);
  }
  ASSERT_TRUE(tracker.tracked(tracked, robot));
  ASSERT_EQ(tracked.stair_id, id);
  for (int frame = 4; frame < 12; ++frame) {
    tracker.update(observe(stair, 0, 2, 0.003, rng), 0.1 * frame, robot);
    ASSERT_TRUE(tracker.tracked(tracked, robot));
    EXPECT_EQ(tracked.stair_id, id) << "frame " << frame;
  }
  // The better track replaced the first one: one track, where the stair really is.
  EXPECT_EQ(tracker.trackCount(), 1u);
  EXPECT_LT((tracked.stair_pose.translation() - stair.nosing(0)).norm(), 0.02);
}

TEST(StairTracker, TheHandOverToABetterPlacedTrackKeepsTheStairsShape) {
  const WorldStair stair;
  const WorldStair first_guess = halfAStepOff(stair);
  // Close to the stair the detections underestimate the rise by 2 cm (the network's masks
  // there): the re-anchored track must not make the published rise jump by that much.
  WorldStair close_view = stair;
  close_view.rise -= 0.02;
  std::mt19937 rng(29);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  StairEstimate tracked;
  for (int frame = 0; frame < 10; ++frame) {
    tracker.update(observe(first_guess, 0, 2, 0.003, rng), 0.1 * frame, robot);
  }
  ASSERT_TRUE(tracker.tracked(tracked, robot));
  const std::uint32_t id = tracked.stair_id;
  double previous_rise = tracked.mean_rise;
  for (int frame = 10; frame < 20; ++frame) {
    StairEstimate seen = observe(stair, 0, 2, 0.003, rng);
    seen.mean_rise = close_view.rise;
    tracker.update(seen, 0.1 * frame, robot);
    ASSERT_TRUE(tracker.tracked(tracked, robot));
    EXPECT_EQ(tracked.stair_id, id) << "frame " << frame;
    EXPECT_LT(std::abs(tracked.mean_rise - previous_rise), 0.005) << "frame " << frame;
    previous_rise = tracked.mean_rise;
  }
  // The hand-over happened: the published stair is where the detections put it.
  EXPECT_EQ(tracker.trackCount(), 1u);
  EXPECT_LT((tracked.stair_pose.translation() - stair.nosing(0)).norm(), 0.02);
}

TEST(StairTracker, DetectionsWithAnotherRiseOnAKnownStairStartNoTrack) {
  const WorldStair stair;
  // Close to the stair the masks can split every riser in two: half the rise, steps half a
  // step apart, so the lattice does not fit; it is no new stair and must not replace this one.
  WorldStair halved = halfAStepOff(stair);
  halved.rise = 0.5 * stair.rise;
  std::mt19937 rng(31);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  const std::uint32_t id = establish(tracker, stair, 6, rng);
  StairEstimate tracked;
  for (int frame = 6; frame < 16; ++frame) {
    EXPECT_EQ(tracker.update(observe(halved, 0, 2, 0.003, rng), 0.1 * frame, robot), 0u)
        << "frame " << frame;
    ASSERT_TRUE(tracker.tracked(tracked, robot));
    EXPECT_EQ(tracked.stair_id, id);
    EXPECT_NEAR(tracked.mean_rise, stair.rise, 0.005);
  }
  EXPECT_EQ(tracker.trackCount(), 1u);
}

TEST(StairTracker, APartialViewOfAWideStairLandsOnItsTrack) {
  // First seen 0.6 m wide (the rest out of view), then, closer, only a stretch of the nosings
  // 0.5 to 1.1 m to the left of that: the nosings' centres lie 0.8 m off the track's, more than
  // its half width and margin, but the nosings overlap it.
  WorldStair stair;
  stair.width = 0.6;
  std::mt19937 rng(37);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  const std::uint32_t id = establish(tracker, stair, 6, rng);
  for (int frame = 6; frame < 12; ++frame) {
    StairEstimate seen = observe(stair, 0, 2, 0.003, rng);
    for (StairStepEstimate& step : seen.steps) {
      step.nosing_start += 0.8 * stair.lateral();
      step.nosing_end += 0.8 * stair.lateral();
    }
    EXPECT_EQ(tracker.update(seen, 0.1 * frame, robot), id) << "frame " << frame;
  }
  EXPECT_EQ(tracker.trackCount(), 1u);
}

TEST(StairTracker, ABetterPlacedTrackReportsTheStairsIdBeforeTakingItOver) {
  const WorldStair stair;
  const WorldStair first_guess = halfAStepOff(stair);
  std::mt19937 rng(41);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  const std::uint32_t id = establish(tracker, first_guess, 6, rng);
  // The better placed track starts, the old one is seen once more (so no hand-over yet), then
  // only the new one: once the old one is no longer recent the new one is published.
  tracker.update(observe(stair, 0, 2, 0.003, rng), 0.6, robot);
  tracker.update(observe(first_guess, 0, 2, 0.003, rng), 0.7, robot);
  StairEstimate tracked;
  for (int frame = 8; frame < 16; ++frame) {
    tracker.update(observe(stair, 0, 2, 0.003, rng), 0.1 * frame, robot);
    ASSERT_TRUE(tracker.tracked(tracked, robot));
    EXPECT_EQ(tracked.stair_id, id) << "frame " << frame;
  }
  EXPECT_LT((tracked.stair_pose.translation() - stair.nosing(0)).norm(), 0.02);
}

TEST(StairTracker, AnOddFrameOnAStairThatIsStillSeenDoesNotReplaceIt) {
  const WorldStair stair;
  const WorldStair odd = halfAStepOff(stair);
  std::mt19937 rng(23);
  StairTracker tracker;
  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  std::uint32_t id = 0;
  for (int frame = 0; frame < 6; ++frame) {
    id = tracker.update(observe(stair, 0, 2, 0.003, rng), 0.1 * frame, robot);
  }
  // Odd frames (twice: enough to confirm a track of their own) between good ones.
  StairEstimate tracked;
  for (int frame = 6; frame < 12; ++frame) {
    const WorldStair& seen = frame % 2 == 0 ? odd : stair;
    tracker.update(observe(seen, 0, 2, 0.003, rng), 0.1 * frame, robot);
    ASSERT_TRUE(tracker.tracked(tracked, robot));
    EXPECT_EQ(tracked.stair_id, id) << "frame " << frame;
    EXPECT_LT((tracked.stair_pose.translation() - stair.nosing(0)).norm(), 0.02)
        << "frame " << frame;
  }
}

}  // namespace
}  // namespace stairnet
