#include "stairnet_ros/input_checks.hpp"

#include <gtest/gtest.h>

namespace stairnet_ros {
namespace {

sensor_msgs::Image makeImage(const std::string& encoding, int width, int height,
                             int bytes_per_pixel, const std::string& frame = "camera") {
  sensor_msgs::Image image;
  image.header.frame_id = frame;
  image.encoding = encoding;
  image.width = width;
  image.height = height;
  image.step = width * bytes_per_pixel;
  image.data.resize(static_cast<std::size_t>(image.step) * height);
  return image;
}

sensor_msgs::CameraInfo makeInfo(int width, int height, double fx, double cx, double cy,
                                 const std::string& frame = "camera") {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = frame;
  info.width = width;
  info.height = height;
  info.K = {fx, 0.0, cx, 0.0, fx, cy, 0.0, 0.0, 1.0};
  return info;
}

TEST(InputChecks, ColorEncodingsMapToTheirChannelOrder) {
  EXPECT_EQ(colorOrderOf("rgb8"), stairnet::ColorOrder::kRGB);
  EXPECT_EQ(colorOrderOf("bgr8"), stairnet::ColorOrder::kBGR);
  EXPECT_EQ(colorOrderOf("mono8"), stairnet::ColorOrder::kGray);
  EXPECT_FALSE(colorOrderOf("rgba8"));
  EXPECT_FALSE(colorOrderOf("16UC1"));
}

TEST(InputChecks, WrongColorEncodingNamesTopicAndEncoding) {
  const auto problem = checkColorImage(makeImage("16UC1", 4, 3, 2), "/camera/color");
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("/camera/color"), std::string::npos) << *problem;
  EXPECT_NE(problem->find("'16UC1'"), std::string::npos) << *problem;
  EXPECT_FALSE(checkColorImage(makeImage("bgr8", 4, 3, 3), "/c"));
}

TEST(InputChecks, TruncatedImageDataIsRejected) {
  sensor_msgs::Image image = makeImage("rgb8", 4, 3, 3);
  image.data.resize(image.data.size() - 1);
  const auto problem = checkColorImage(image, "/c");
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("35 bytes"), std::string::npos) << *problem;

  sensor_msgs::Image short_step = makeImage("mono8", 4, 3, 1);
  short_step.step = 3;
  EXPECT_TRUE(checkColorImage(short_step, "/c"));
  EXPECT_TRUE(checkColorImage(makeImage("rgb8", 0, 0, 3), "/c"));
}

TEST(InputChecks, DepthAcceptsMillimetresAndMetresOnly) {
  EXPECT_FALSE(checkDepthImage(makeImage("16UC1", 4, 3, 2), "/d"));
  EXPECT_FALSE(checkDepthImage(makeImage("32FC1", 4, 3, 4), "/d"));
  const auto problem = checkDepthImage(makeImage("rgb8", 4, 3, 3), "/camera/depth");
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("/camera/depth"), std::string::npos);
  EXPECT_NE(problem->find("'rgb8'"), std::string::npos);
}

TEST(InputChecks, AspectRatioAllowsRoundingOnly) {
  EXPECT_TRUE(sameAspectRatio({640, 480}, {320, 240}));
  EXPECT_TRUE(sameAspectRatio({1280, 720}, {640, 360}));
  EXPECT_TRUE(sameAspectRatio({640, 480}, {427, 320}));  // 320.25: rounding
  EXPECT_FALSE(sameAspectRatio({640, 480}, {640, 360}));
  EXPECT_FALSE(sameAspectRatio({1280, 720}, {848, 480}));  // 16:9 vs 53:30
  EXPECT_FALSE(sameAspectRatio({0, 480}, {640, 480}));
}

TEST(InputChecks, AlignmentNeedsTheSameFrameAndAspect) {
  const auto color = makeImage("rgb8", 640, 480, 3, "color");
  EXPECT_FALSE(checkAlignment(color, "/c", makeImage("16UC1", 320, 240, 2, "color"), "/d"));
  const auto other_frame =
      checkAlignment(color, "/c", makeImage("16UC1", 640, 480, 2, "depth"), "/d");
  ASSERT_TRUE(other_frame);
  EXPECT_NE(other_frame->find("frame_id 'depth'"), std::string::npos) << *other_frame;
  const auto other_aspect =
      checkAlignment(color, "/c", makeImage("16UC1", 640, 360, 2, "color"), "/d");
  ASSERT_TRUE(other_aspect);
  EXPECT_NE(other_aspect->find("640x360"), std::string::npos) << *other_aspect;
}

TEST(InputChecks, IntrinsicsAtTheImageResolutionAreTakenAsIs) {
  stairnet::PinholeIntrinsics k;
  EXPECT_FALSE(intrinsicsFor(makeInfo(640, 480, 600.0, 320.0, 240.0), "/i",
                             makeImage("16UC1", 640, 480, 2), "/d", k));
  EXPECT_DOUBLE_EQ(k.fx, 600.0);
  EXPECT_DOUBLE_EQ(k.cy, 240.0);
  EXPECT_EQ(k.width, 640);
  // A CameraInfo without size describes the image it comes with.
  EXPECT_FALSE(intrinsicsFor(makeInfo(0, 0, 600.0, 320.0, 240.0), "/i",
                             makeImage("16UC1", 320, 240, 2), "/d", k));
  EXPECT_EQ(k.width, 320);
  EXPECT_DOUBLE_EQ(k.fx, 600.0);
}

TEST(InputChecks, IntrinsicsForAnotherResolutionAreRescaled) {
  stairnet::PinholeIntrinsics k;
  ASSERT_FALSE(intrinsicsFor(makeInfo(640, 480, 600.0, 319.5, 239.5), "/i",
                             makeImage("16UC1", 320, 240, 2), "/d", k));
  EXPECT_DOUBLE_EQ(k.fx, 300.0);
  EXPECT_DOUBLE_EQ(k.fy, 300.0);
  // Pixel centres: (319.5 + 0.5) / 2 - 0.5.
  EXPECT_DOUBLE_EQ(k.cx, 159.5);
  EXPECT_DOUBLE_EQ(k.cy, 119.5);
  EXPECT_EQ(k.size(), cv::Size(320, 240));
}

TEST(InputChecks, BadIntrinsicsAreRejectedWithTheReason) {
  stairnet::PinholeIntrinsics k;
  sensor_msgs::CameraInfo zero = makeInfo(640, 480, 0.0, 0.0, 0.0);
  zero.K[8] = 0.0;
  const auto all_zero =
      intrinsicsFor(zero, "/camera/info", makeImage("16UC1", 640, 480, 2), "/d", k);
  ASSERT_TRUE(all_zero);
  EXPECT_NE(all_zero->find("/camera/info: K is all zero"), std::string::npos) << *all_zero;

  const auto negative = intrinsicsFor(makeInfo(640, 480, -5.0, 320.0, 240.0), "/i",
                                      makeImage("16UC1", 640, 480, 2), "/d", k);
  ASSERT_TRUE(negative);
  EXPECT_NE(negative->find("fx -5"), std::string::npos) << *negative;

  const auto aspect = intrinsicsFor(makeInfo(640, 480, 600.0, 320.0, 240.0), "/i",
                                    makeImage("16UC1", 640, 360, 2), "/d", k);
  ASSERT_TRUE(aspect);
  EXPECT_NE(aspect->find("640x480"), std::string::npos) << *aspect;

  const auto frame = intrinsicsFor(makeInfo(640, 480, 600.0, 320.0, 240.0, "elsewhere"), "/i",
                                   makeImage("16UC1", 640, 480, 2, "camera"), "/d", k);
  ASSERT_TRUE(frame);
  EXPECT_NE(frame->find("'elsewhere'"), std::string::npos) << *frame;
}

}  // namespace
}  // namespace stairnet_ros
