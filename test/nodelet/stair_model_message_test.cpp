#include "stairnet_ros/stair_model_message.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "stairnet/class_mask.hpp"
#include "stairnet/stair_perception.hpp"
#include "stairnet_ros/geometry_markers.hpp"

namespace stairnet_ros {
namespace {

stairnet::Detection detectionWithLines() {
  stairnet::Detection detection;
  stairnet::StairLine convex;
  convex.type = stairnet::LineType::kConvex;
  convex.start = {10.5f, 50.5f};
  convex.end = {150.5f, 50.5f};
  convex.confidence = 0.8f;
  convex.cell_count = 6;
  stairnet::StairLine concave = convex;
  concave.type = stairnet::LineType::kConcave;
  concave.start.y = concave.end.y = 80.5f;
  concave.confidence = 0.9f;
  concave.cell_count = 3;
  detection.lines = {convex, concave};
  detection.class_mask = cv::Mat(120, 160, CV_8UC1, cv::Scalar(stairnet::kBackground));
  detection.clouds.riser.resize(7);
  detection.clouds.tread.resize(11);
  return detection;
}

// The FrameResult of `detection` with `depth` (may be empty), without the 3D stair model.
const stairnet::FrameResult& resultOf(stairnet::StairPerception& perception,
                                      const stairnet::Detection& detection, const cv::Mat& depth,
                                      const stairnet::PinholeIntrinsics& k = {}) {
  stairnet::FrameInput input;
  input.image = cv::Mat(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
  input.depth = depth;
  input.depth_intrinsics = k;
  return perception.processDetection(detection, input, stairnet::FramePose());
}

stairnet::StairPerceptionParams noStairModel() {
  stairnet::StairPerceptionParams params;
  params.stair_model = false;
  return params;
}

std_msgs::Header header() {
  std_msgs::Header h;
  h.stamp = ros::Time(100, 200);
  h.frame_id = "camera_color_optical_frame";
  return h;
}

TEST(StairModelMessage, LinesGet3dEndpointsFromTheDepth) {
  cv::Mat depth(120, 160, CV_32FC1, cv::Scalar(1.5f));
  stairnet::PinholeIntrinsics k;
  k.fx = k.fy = 100.0;
  k.cx = 79.5;
  k.cy = 59.5;
  k.width = 160;
  k.height = 120;
  stairnet::StairPerception perception(noStairModel());
  StairModelTimings timings;
  timings.inference_ms = 20.0;
  timings.postprocess_ms = 3.0;
  timings.latency_ms = 40.0;
  timings.overhead_cpu_ms = 2.5;

  StairModel model;
  fillStairModel(resultOf(perception, detectionWithLines(), depth, k), header(), timings, model);
  EXPECT_EQ(model.header.stamp, ros::Time(100, 200));
  EXPECT_EQ(model.header.frame_id, "camera_color_optical_frame");
  ASSERT_EQ(model.lines.size(), 2u);
  const StairLine& convex = model.lines[0];
  EXPECT_EQ(convex.type, StairLine::CONVEX);
  EXPECT_FLOAT_EQ(convex.confidence, 0.8f);
  EXPECT_EQ(convex.cell_count, 6u);
  EXPECT_DOUBLE_EQ(convex.image_start.x, 10.5);
  EXPECT_DOUBLE_EQ(convex.image_end.x, 150.5);
  // Pixel (10, 50) at 1.5 m: x = (10 - 79.5) / 100 * 1.5, y = (50 - 59.5) / 100 * 1.5.
  EXPECT_NEAR(convex.start.x, (10 - 79.5) / 100.0 * 1.5, 1e-6);
  EXPECT_NEAR(convex.start.y, (50 - 59.5) / 100.0 * 1.5, 1e-6);
  EXPECT_NEAR(convex.start.z, 1.5, 1e-6);
  EXPECT_NEAR(convex.end.x, (150 - 79.5) / 100.0 * 1.5, 1e-6);
  EXPECT_EQ(model.lines[1].type, StairLine::CONCAVE);

  EXPECT_TRUE(model.detected);
  EXPECT_FLOAT_EQ(model.confidence, 0.9f);
  EXPECT_EQ(model.riser_point_count, 7u);
  EXPECT_EQ(model.tread_point_count, 11u);
  EXPECT_FLOAT_EQ(model.inference_ms, 20.0f);
  EXPECT_FLOAT_EQ(model.postprocess_ms, 3.0f);
  EXPECT_FLOAT_EQ(model.latency_ms, 40.0f);
  EXPECT_FLOAT_EQ(model.overhead_cpu_ms, 2.5f);
  // Geometry is left to the 3D stair model.
  EXPECT_EQ(model.step_count, 0u);
  EXPECT_TRUE(model.steps.empty());
  EXPECT_TRUE(std::isnan(model.mean_rise));
  EXPECT_TRUE(std::isnan(model.width));
  EXPECT_TRUE(std::isnan(model.stair_pose.position.x));
  EXPECT_DOUBLE_EQ(model.stair_pose.orientation.w, 1.0);
  EXPECT_FALSE(model.gravity_aligned);
  EXPECT_EQ(model.direction, StairModel::DIRECTION_UNKNOWN);
}

TEST(StairModelMessage, WithoutDepthThe3dEndpointsAreNaN) {
  stairnet::StairPerception perception(noStairModel());
  StairModel model;
  fillStairModel(resultOf(perception, detectionWithLines(), cv::Mat()), header(), {}, model);
  ASSERT_EQ(model.lines.size(), 2u);
  EXPECT_TRUE(std::isnan(model.lines[0].start.x));
  EXPECT_TRUE(std::isnan(model.lines[0].end.z));
  EXPECT_DOUBLE_EQ(model.lines[0].image_start.y, 50.5);
}

TEST(StairModelMessage, SurfacesAloneCountAsADetection) {
  stairnet::Detection detection;
  detection.class_mask = cv::Mat(10, 10, CV_8UC1, cv::Scalar(stairnet::kBackground));
  stairnet::StairPerceptionParams params = noStairModel();
  params.min_surface_fraction = 0.05;
  stairnet::StairPerception perception(params);
  StairModel model;
  fillStairModel(resultOf(perception, detection, cv::Mat()), header(), {}, model);
  EXPECT_FALSE(model.detected);
  EXPECT_FLOAT_EQ(model.confidence, 0.0f);

  detection.class_mask(cv::Rect(0, 0, 5, 1)).setTo(stairnet::kTread);  // 5 %
  EXPECT_DOUBLE_EQ(stairnet::surfaceFraction(detection.class_mask), 0.05);
  fillStairModel(resultOf(perception, detection, cv::Mat()), header(), {}, model);
  EXPECT_TRUE(model.detected);
  EXPECT_TRUE(model.lines.empty());
}

TEST(StairModelMessage, NoStairDeletesTheMarkers) {
  stairnet::StairEstimate nothing;
  visualization_msgs::MarkerArray markers;
  appendGeometryMarkers(nothing, header(), 0, false, markers);
  ASSERT_EQ(markers.markers.size(), 3u);
  for (const auto& marker : markers.markers) {
    EXPECT_EQ(marker.action, visualization_msgs::Marker::DELETE);
  }
  StairModel model;
  fillGeometryFields(nothing, model);
  EXPECT_TRUE(std::isnan(model.mean_rise));
  EXPECT_EQ(model.step_count, 0u);
  EXPECT_TRUE(model.steps.empty());
}

}  // namespace
}  // namespace stairnet_ros
