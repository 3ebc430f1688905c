#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "stairnet/geometry/depth_patch_support.hpp"

namespace stairnet {
namespace {

// A 64 x 48 camera (f = 50) 1 m above a floor, looking straight down: stair frame x = camera
// x, y = -camera y, z = -camera z. Every pixel's depth is 1 m, so pixel (u, v) sees the floor
// point x = (u - 32) / 50, y = -(v - 24) / 50.
struct DownwardView {
  PinholeIntrinsics intrinsics;
  cv::Mat depth;
  Eigen::Isometry3d camera_from_stair = Eigen::Isometry3d::Identity();
  DepthPatchSupport patches;

  explicit DownwardView(double max_samples = 1e6) {
    intrinsics.fx = intrinsics.fy = 50.0;
    intrinsics.cx = 32.0;
    intrinsics.cy = 24.0;
    intrinsics.width = 64;
    intrinsics.height = 48;
    depth = cv::Mat(48, 64, CV_32FC1, cv::Scalar(1.0f));
    Eigen::Isometry3d stair_from_camera = Eigen::Isometry3d::Identity();
    stair_from_camera.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    stair_from_camera.translation() = Eigen::Vector3d(0, 0, 1);
    camera_from_stair = stair_from_camera.inverse();
    patches.setCamera(Eigen::Vector3f(0, 0, 1));
    // A step box over x, y in [-0.25, 0.25], z in [-0.1, 0]: image columns 19.5 - 44.5 and rows
    // 11.5 - 36.5 at the floor (narrower at z = -0.1), so 27 x 27 pixels.
    DepthPatchSupport::StepBox box;
    box.nosing_x = -0.25;
    box.height = 0.0;
    box.rise = 0.1;
    box.run = 0.5;
    box.y_low = -0.25;
    box.y_high = 0.25;
    patches.sampleRays(intrinsics, depth, camera_from_stair, box, max_samples);
  }
};

TEST(DepthPatchSupport, SamplesThePixelsOfTheStepBox) {
  const DownwardView view;
  EXPECT_EQ(view.patches.rayCount(), 27u * 27u);
  EXPECT_DOUBLE_EQ(view.patches.pointWeight(), 1.0);
}

TEST(DepthPatchSupport, ThinsToAboutMaxSamplesAndWeighsEachRay) {
  // 729 pixels for 100 samples: every 3rd column and row (ceil(sqrt(7.29)) = 3), 9 pixels each.
  const DownwardView view(100.0);
  EXPECT_EQ(view.patches.rayCount(), 9u * 9u);
  EXPECT_DOUBLE_EQ(view.patches.pointWeight(), 9.0);
}

TEST(DepthPatchSupport, TheFloorSupportsATreadAtItsHeight) {
  const DownwardView view;
  // x, y within +-0.21: columns 22-42 and rows 14-34, 21 x 21 pixels, all on the plane.
  std::vector<float> heights, fronts;
  const DepthPatchSupport::Support support = view.patches.treadSupport(
      0.0, -0.21, 0.21, -0.21, 0.21, 0.1, DepthPatchSupport::Edges(), &heights, &fronts);
  EXPECT_EQ(support.candidates, 441);
  EXPECT_EQ(support.on_plane, 441);
  EXPECT_EQ(support.ambiguous, 0);
  ASSERT_EQ(heights.size(), 441u);
  EXPECT_NEAR(heights[0], 0.0f, 1e-6f);
  ASSERT_EQ(fronts.size(), 441u);
  EXPECT_NEAR(*std::min_element(fronts.begin(), fronts.end()), -0.2f, 1e-6f);  // column 22
}

TEST(DepthPatchSupport, PointsNearAnEdgePlaneAreAmbiguous) {
  const DownwardView view;
  // A riser plane at x = 0 with a 1 cm band: column 32 (x = 0) of the 21 columns lies on it.
  DepthPatchSupport::Edges risers;
  risers.low = 0.0;
  risers.band = 0.01;
  const DepthPatchSupport::Support support =
      view.patches.treadSupport(0.0, -0.21, 0.21, -0.21, 0.21, 0.1, risers, nullptr, nullptr);
  EXPECT_EQ(support.on_plane, 441);
  EXPECT_EQ(support.ambiguous, 21);
}

TEST(DepthPatchSupport, ATreadAboveTheFloorIsReachedButNotSupported) {
  const DownwardView view;
  // The rays cross z = 0.2 at t = 0.8 of their length and end 0.2 m behind it: every ray of the
  // box meets the patch within +-0.21 there (|x| <= 0.25 * 0.8), none ends on it.
  const DepthPatchSupport::Support support = view.patches.treadSupport(
      0.2, -0.21, 0.21, -0.21, 0.21, 0.1, DepthPatchSupport::Edges(), nullptr, nullptr);
  EXPECT_EQ(support.candidates, 729);
  EXPECT_EQ(support.on_plane, 0);
  // The x where each passing ray crosses the plane: 0.8 times its floor point's, so columns
  // 19-45 cross at 0.8 * (u - 32) / 50.
  std::vector<float> passing;
  view.patches.treadSupport(0.2, -0.21, 0.21, -0.21, 0.21, 0.1, DepthPatchSupport::Edges(), nullptr,
                            nullptr, &passing);
  ASSERT_EQ(passing.size(), 729u);
  EXPECT_NEAR(*std::min_element(passing.begin(), passing.end()), 0.8f * -13.0f / 50.0f, 1e-5f);
  EXPECT_NEAR(*std::max_element(passing.begin(), passing.end()), 0.8f * 13.0f / 50.0f, 1e-5f);
}

TEST(DepthPatchSupport, RaysEndingOnTheTreadAreNotPassing) {
  const DownwardView view;
  std::vector<float> passing;
  const DepthPatchSupport::Support support = view.patches.treadSupport(
      0.0, -0.21, 0.21, -0.21, 0.21, 0.1, DepthPatchSupport::Edges(), nullptr, nullptr, &passing);
  EXPECT_EQ(support.on_plane, 441);
  EXPECT_TRUE(passing.empty());
}

TEST(DepthPatchSupport, ATreadBelowTheFloorIsHiddenAndOneAboveTheCameraUnseen) {
  const DownwardView view;
  // Below: the floor occludes it (points in front of the plane are no evidence).
  EXPECT_EQ(view.patches
                .treadSupport(-0.2, -0.21, 0.21, -0.21, 0.21, 0.1, DepthPatchSupport::Edges(),
                              nullptr, nullptr)
                .candidates,
            0);
  // Above the camera: seen from below, not from its top.
  EXPECT_EQ(view.patches
                .treadSupport(1.5, -0.21, 0.21, -0.21, 0.21, 0.1, DepthPatchSupport::Edges(),
                              nullptr, nullptr)
                .candidates,
            0);
}

TEST(DepthPatchSupport, NoRayOfTheFloorEndsOnARiserAhead) {
  const DownwardView view;
  // The riser x = 0.5 facing the camera, z in [-0.1, 0]: the rays cross x = 0.5 only a metre or
  // more below the floor.
  const DepthPatchSupport::Support support = view.patches.riserSupport(
      0.5, -0.1, 0.0, -0.21, 0.21, 0.5, DepthPatchSupport::Edges(), nullptr);
  EXPECT_EQ(support.candidates, 0);
}

}  // namespace
}  // namespace stairnet
