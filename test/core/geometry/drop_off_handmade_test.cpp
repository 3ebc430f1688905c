// DropOffDetector on hand-made, noise-free depth: a camera 0.6 m above its floor looking ahead
// and down, the floor ending at an edge across the view (a landing) with the lower floor seen
// past it or nothing, and floors that do not drop: a table ahead, a floor leaving the sensor's
// range.

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "stairnet/geometry/drop_off.hpp"

namespace stairnet {
namespace {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

PinholeIntrinsics intrinsics() {
  PinholeIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = k.fy = 615.0;
  k.cx = 319.5;
  k.cy = 239.5;
  return k;
}

// The target frame stands on the floor under the camera (x ahead, z up); the optical frame
// (z ahead, y down) pitched down by pitch_deg, height above the floor.
Eigen::Isometry3d targetFromCamera(double height, double pitch_deg) {
  Eigen::Matrix3d level;
  level.col(0) = -Eigen::Vector3d::UnitY();
  level.col(1) = -Eigen::Vector3d::UnitZ();
  level.col(2) = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()) * level;
  pose.translation() = Eigen::Vector3d(0.0, 0.0, height);
  return pose;
}

// A level slab at height z over x in [x_begin, x_end] (any y), with its front face (towards
// the camera) down to z - thickness.
struct Slab {
  double z, x_begin, x_end, thickness;
};

// Ray distance to the nearest slab (top or front face), kNoHit when none.
double hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& ray, const Slab& slab) {
  double best = kNoHit;
  if (std::abs(ray.z()) > 1e-12) {
    const double t = (slab.z - origin.z()) / ray.z();
    const double x = origin.x() + t * ray.x();
    if (t > 0.0 && x >= slab.x_begin && x <= slab.x_end) best = t;
  }
  if (slab.thickness > 0.0 && std::abs(ray.x()) > 1e-12) {
    const double t = (slab.x_begin - origin.x()) / ray.x();
    const double z = origin.z() + t * ray.z();
    if (t > 0.0 && z <= slab.z && z >= slab.z - slab.thickness) best = std::min(best, t);
  }
  return best;
}

// CV_32FC1 depth (metres, 0 = none) of the slabs, nothing farther than max_range.
cv::Mat render(const Eigen::Isometry3d& target_from_camera, const std::vector<Slab>& slabs,
               double max_range = 6.0) {
  const PinholeIntrinsics k = intrinsics();
  cv::Mat depth(k.height, k.width, CV_32FC1, cv::Scalar(0.0f));
  const Eigen::Vector3d origin = target_from_camera.translation();
  for (int row = 0; row < k.height; ++row) {
    for (int col = 0; col < k.width; ++col) {
      const Eigen::Vector3d optical((col - k.cx) / k.fx, (row - k.cy) / k.fy, 1.0);
      const Eigen::Vector3d ray = target_from_camera.linear() * optical;
      double t = kNoHit;
      for (const Slab& slab : slabs) t = std::min(t, hit(origin, ray, slab));
      if (t * optical.norm() <= max_range) depth.at<float>(row, col) = static_cast<float>(t);
    }
  }
  return depth;
}

struct Detected {
  bool found = false;
  DropOff drop_off;
  StairEstimate estimate;
};

Detected detect(const cv::Mat& depth, const Eigen::Isometry3d& target_from_camera) {
  Detected d;
  DropOffDetector detector;
  d.found = detector.detect(depth, intrinsics(), target_from_camera, Eigen::Vector3d::UnitZ(),
                            d.drop_off);
  fillDropOffEstimate(d.drop_off, Eigen::Vector3d::UnitZ(), d.estimate);
  return d;
}

TEST(DropOffHandMade, LandingEdgeWithTheLowerFloorInView) {
  // The landing ends 2 m ahead; the floor 0.5 m below runs on to 6 m.
  const Eigen::Isometry3d pose = targetFromCamera(0.6, 25.0);
  const Detected d = detect(render(pose, {{0.0, -1.0, 2.0, 0.0}, {-0.5, 2.0, 6.0, 0.0}}), pose);
  ASSERT_TRUE(d.found);
  const StairEstimate& e = d.estimate;
  EXPECT_TRUE(e.detected);
  EXPECT_TRUE(e.drop_off);
  EXPECT_EQ(e.step_count, 0);
  EXPECT_EQ(e.direction, StairDirection::kDescending);
  // One pixel's footprint on the floor at 2 m is 2^2 / (615 * 0.6) = 11 mm.
  EXPECT_NEAR(e.distance_to_first_step, 2.0, 0.011);
  EXPECT_NEAR(e.drop_height, 0.5, 0.01);
  EXPECT_NEAR(e.drop_edge_start.z(), 0.0, 0.005);
  EXPECT_NEAR(e.drop_edge_start.x(), 2.0, 0.011);
  EXPECT_NEAR(e.drop_edge_end.x(), 2.0, 0.011);
  // Up the flight is back towards the camera; the stair frame's origin on the edge.
  EXPECT_NEAR(d.drop_off.up_flight.x(), -1.0, 1e-3);
  EXPECT_NEAR(e.stair_pose.translation().x(), 2.0, 0.011);
  // The edge spans the view's width at 2 m (about 2 * 2 * 320 / 615 m, less the border).
  EXPECT_GT(e.width, 1.5);
}

TEST(DropOffHandMade, LandingEdgeWithNothingInViewPastIt) {
  // The floor below lies beyond the sensor's range: past the edge the depth has nothing.
  const Eigen::Isometry3d pose = targetFromCamera(0.6, 25.0);
  const Detected d = detect(render(pose, {{0.0, -1.0, 2.5, 0.0}}), pose);
  ASSERT_TRUE(d.found);
  EXPECT_NEAR(d.estimate.distance_to_first_step, 2.5, 2.5 * 2.5 / (615 * 0.6));
  EXPECT_TRUE(std::isnan(d.estimate.drop_height));
  EXPECT_EQ(d.estimate.step_count, 0);
}

TEST(DropOffHandMade, FloorLeavingTheSensorsRangeIsNoDropOff) {
  // A floor that goes on: the depth ends where the range does (6 m), not at an edge.
  const Eigen::Isometry3d pose = targetFromCamera(1.0, 5.0);
  DropOffDetector detector;
  DropOff drop_off;
  EXPECT_FALSE(detector.detect(render(pose, {{0.0, -1.0, 50.0, 0.0}}), intrinsics(), pose,
                               Eigen::Vector3d::UnitZ(), drop_off));
  EXPECT_FALSE(drop_off.found);
}

TEST(DropOffHandMade, TableAheadIsNoDropOff) {
  // Seen from above, a table top's far edge drops to the floor behind it; the robot's floor
  // ends at the table's front (higher), so there is no drop-off. Camera above and below the
  // table's top.
  for (const double height : {1.1, 0.6}) {
    const Eigen::Isometry3d pose = targetFromCamera(height, 25.0);
    const std::vector<Slab> room = {{0.0, -1.0, 6.0, 0.0}, {0.75, 1.2, 2.0, 0.04}};
    DropOffDetector detector;
    DropOff drop_off;
    EXPECT_FALSE(
        detector.detect(render(pose, room), intrinsics(), pose, Eigen::Vector3d::UnitZ(), drop_off))
        << "camera at " << height << " m: " << detector.failureReason();
  }
}

TEST(DropOffHandMade, MillimetreDepthGivesTheSameEdge) {
  const Eigen::Isometry3d pose = targetFromCamera(0.6, 25.0);
  const cv::Mat metres = render(pose, {{0.0, -1.0, 2.0, 0.0}, {-0.5, 2.0, 6.0, 0.0}});
  cv::Mat millimetres;
  metres.convertTo(millimetres, CV_16UC1, 1000.0);
  const Detected a = detect(metres, pose), b = detect(millimetres, pose);
  ASSERT_TRUE(a.found && b.found);
  EXPECT_NEAR(a.estimate.distance_to_first_step, b.estimate.distance_to_first_step, 0.005);
}

TEST(DropOffHandMade, ShortStairOnTheFloorBeforeTheEdgeGivesWay) {
  // The landing's edge at 2 m; a "stair" with nosings at 0.8 and 1.1 m lies on the floor the
  // depth follows level to the edge; one whose top nosing is the edge descends from it.
  const Eigen::Isometry3d pose = targetFromCamera(0.6, 25.0);
  const Detected d = detect(render(pose, {{0.0, -1.0, 2.0, 0.0}, {-0.5, 2.0, 6.0, 0.0}}), pose);
  ASSERT_TRUE(d.found);
  const auto stair = [](std::initializer_list<double> nosings) {
    StairEstimate e;
    e.detected = true;
    for (const double x : nosings) {
      StairStepEstimate step;
      step.nosing_start = Eigen::Vector3d(x, -0.4, 0.0);
      step.nosing_end = Eigen::Vector3d(x, 0.4, 0.0);
      e.steps.push_back(step);
    }
    e.step_count = static_cast<int>(e.steps.size());
    return e;
  };
  EXPECT_TRUE(stairLiesBeforeDropOff(stair({0.8, 1.1}), d.drop_off, pose));
  EXPECT_FALSE(stairLiesBeforeDropOff(stair({2.0, 2.3}), d.drop_off, pose));
  EXPECT_FALSE(stairLiesBeforeDropOff(stair({1.1, 1.95}), d.drop_off, pose));
  EXPECT_FALSE(stairLiesBeforeDropOff(stair({0.8}), DropOff(), pose));
}

}  // namespace
}  // namespace stairnet
