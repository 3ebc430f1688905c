// LevelBandLabeler on hand-made depth images: a camera 1 m above a floor looking straight
// ahead (optical y down = -up), so a pixel row's depth puts its point at a known height.

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "stairnet/class_mask.hpp"
#include "stairnet/geometry/level_band_labels.hpp"

namespace stairnet {
namespace {

constexpr int kWidth = 320, kHeight = 240;

PinholeIntrinsics intrinsics() {
  PinholeIntrinsics k;
  k.fx = k.fy = 300.0;
  k.cx = 160.0;
  k.cy = 120.0;
  k.width = kWidth;
  k.height = kHeight;
  return k;
}

const Eigen::Vector3d kUp(0.0, -1.0, 0.0);

// A wall 2.5 m ahead with the D435's depth noise (sigma 0.002 z^2): its rows spread over all
// heights.
cv::Mat noisyWall() {
  cv::Mat noise(kHeight, kWidth, CV_32FC1);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, 2500.0, 2000.0 * 0.002 * 2.5 * 2.5);
  cv::Mat depth;
  noise.convertTo(depth, CV_16UC1);
  return depth;
}

// Depth (mm) that puts row `row`'s points `drop` metres below the camera (rows below the
// principal point only).
std::uint16_t depthAtDrop(int row, double drop) {
  const double ray_y = (row - intrinsics().cy) / intrinsics().fy;
  return static_cast<std::uint16_t>(std::lround(1000.0 * drop / ray_y));
}

TEST(LevelBandLabels, LabelsAThinBandAtOneHeightTread) {
  // Rows 150-159 (ten rows, too thin for the classifier's chords) see a level 0.15 m below the
  // camera, 1.2-1.5 m ahead; the other rows see the wall.
  cv::Mat depth = noisyWall();
  for (int row = 150; row <= 159; ++row) depth.row(row).setTo(depthAtDrop(row, 0.15));
  cv::Mat labels(kHeight, kWidth, CV_8UC1, cv::Scalar(kBackground));
  LevelBandLabeler labeler;
  ASSERT_EQ(labeler.label(depth, intrinsics(), kUp, labels), 1);
  EXPECT_NEAR(labeler.levels().front(), -0.15, 0.005);
  // The band's pixels on the stride-2 grid are tread now, the wall's are not.
  EXPECT_EQ(labels.at<std::uint8_t>(152, 100), kTread);
  EXPECT_EQ(labels.at<std::uint8_t>(158, 200), kTread);
  EXPECT_EQ(labels.at<std::uint8_t>(100, 100), kBackground);
  EXPECT_EQ(labels.at<std::uint8_t>(200, 100), kBackground);
}

TEST(LevelBandLabels, LeavesLabelledPixelsAndSpreadSurfacesAlone) {
  // A wall alone has no level; a band the classifier already labelled riser stays riser.
  cv::Mat depth = noisyWall();
  for (int row = 150; row <= 159; ++row) depth.row(row).setTo(depthAtDrop(row, 0.15));
  cv::Mat labels(kHeight, kWidth, CV_8UC1, cv::Scalar(kBackground));
  labels.rowRange(150, 160).setTo(kRiser);
  LevelBandLabeler labeler;
  EXPECT_EQ(labeler.label(depth, intrinsics(), kUp, labels), 0);
  EXPECT_EQ(labels.at<std::uint8_t>(152, 100), kRiser);
  EXPECT_EQ(labels.at<std::uint8_t>(100, 100), kBackground);
}

TEST(LevelBandLabels, NeedsAsManyPixelsAsASurface) {
  // 100 pixels of one row at one height: 50 on the stride-2 grid, 200 pixels, fewer than 400.
  cv::Mat depth = noisyWall();
  depth.row(150).colRange(100, 200).setTo(depthAtDrop(150, 0.15));
  cv::Mat labels(kHeight, kWidth, CV_8UC1, cv::Scalar(kBackground));
  LevelBandLabeler labeler;
  EXPECT_EQ(labeler.label(depth, intrinsics(), kUp, labels), 0);
  // Bad input labels nothing.
  EXPECT_EQ(labeler.label(cv::Mat(), intrinsics(), kUp, labels), 0);
  EXPECT_EQ(labeler.label(depth, intrinsics(), Eigen::Vector3d::Zero(), labels), 0);
}

}  // namespace
}  // namespace stairnet
