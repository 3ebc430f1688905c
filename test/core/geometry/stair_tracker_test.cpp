#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "stairnet/geometry/stair_tracker.hpp"

namespace stairnet {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A stair in the fixed frame: lattice step k's nosing centre at origin + k (run, rise) along
// the climbing direction `yaw`.
struct WorldStair {
  Eigen::Vector3d origin = Eigen::Vector3d(3.0, 1.0, 0.0);
  double yaw = 0.4;
  double rise = 0.17;
  double run = 0.28;
  double width = 1.1;
  int steps = 6;  // lattice 0 .. steps - 1

  Eigen::Vector3d climb() const { return {std::cos(yaw), std::sin(yaw), 0.0}; }
  Eigen::Vector3d lateral() const { return Eigen::Vector3d::UnitZ().cross(climb()); }
  Eigen::Vector3d nosing(int k) const {
    return origin + k * run * climb() + k * rise * Eigen::Vector3d::UnitZ();
  }
};

// A per-frame estimate of steps first..last (walking order ascending), with Gaussian noise of
// `sigma` on every nosing coordinate, rise, run and width, and the climbing direction turned by
// yaw noise.
StairEstimate observe(const WorldStair& stair, int first, int last, double sigma, std::mt19937& rng,
                      bool width_seen = true) {
  std::normal_distribution<double> noise(0.0, sigma);
  StairEstimate e;
  e.detected = true;
  e.gravity_aligned = true;
  e.confidence = 0.8;
  e.direction = StairDirection::kAscending;
  const double yaw = stair.yaw + noise(rng) * 0.1;
  const Eigen::Vector3d climb(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(climb);
  for (int k = first; k <= last; ++k) {
    StairStepEstimate step;
    step.index = k - first;
    const Eigen::Vector3d centre =
        stair.nosing(k) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    step.rise = stair.rise + noise(rng);
    step.run = k < last ? stair.run + noise(rng) : kNotEstimated;
    step.width = width_seen ? stair.width + noise(rng) : kNotEstimated;
    step.rise_stddev = step.run_stddev = step.width_stddev = sigma;
    const double half = 0.5 * (width_seen ? step.width : 0.6);
    step.nosing_start = centre - half * lateral;
    step.nosing_end = centre + half * lateral;
    step.height = centre.z() - stair.nosing(first).z();
    e.steps.push_back(step);
  }
  e.step_count = static_cast<int>(e.steps.size());
  e.mean_rise = stair.rise + noise(rng) / std::sqrt(e.step_count);
  e.mean_run = stair.run + noise(rng) / std::sqrt(e.step_count);
  e.width = width_seen ? stair.width + noise(rng) : kNotEstimated;
  e.mean_rise_stddev = e.mean_run_stddev = sigma / std::sqrt(e.step_count);
  e.width_stddev = sigma;
  e.stair_pose.linear().col(0) = climb;
  e.stair_pose.linear().col(1) = lateral;
  e.stair_pose.linear().col(2) = Eigen::Vector3d::UnitZ();
  e.stair_pose.translation() = e.steps.front().nosingCentre();
  return e;
}

double standardDeviation(const std::vector<double>& values) {
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double sum = 0.0;
  for (double v : values) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

// The same stair with its lattice half a step off (a wrong first estimate from far away):
// detections of the real stair do not fit it.
WorldStair halfAStepOff(const WorldStair& stair) {
  WorldStair off = stair;
  off.origin += 0.5 * stair.run * stair.climb() + Eigen::Vector3d(0.0, 0.0, 0.5 * stair.rise);
  return off;
}

// Feeds `frames` detections of steps 0-2 of `stair`, 0.1 s apart from t = 0; the id it got.
std::uint32_t establish(StairTracker& tracker, const WorldStair& stair, int frames,
                        std::mt19937& rng) {
  std::uint32_t id = 0;
  for (int frame = 0; frame < frames; ++frame) {
    id = tracker.update(observe(stair, 0, 2, 0.003, rng), 0.1 * frame, Eigen::Vector3d::Zero());
  }
  return id;
}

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
