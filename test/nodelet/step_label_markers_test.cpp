#include "stairnet_ros/step_label_markers.hpp"

#include <limits>

#include <gtest/gtest.h>

namespace stairnet_ros {
namespace {

using visualization_msgs::Marker;

const ros::Time kStamp(42.5);

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

// A hand-made stair of `count` steps in `frame`, `ahead` metres along x: 1 m wide along y
// (nosing_start at y = -0.5), runs 0.281 m, rises 0.172 m then 0.168 m; the last run not
// measured. The stair frame is the model's frame (up = z).
StairModel stair(const std::string& frame, int count, double ahead) {
  StairModel model;
  model.header.stamp = kStamp;
  model.header.frame_id = frame;
  model.detected = count > 0;
  model.step_count = static_cast<std::uint32_t>(count);
  model.stair_pose.orientation.w = 1.0;
  for (int i = 0; i < count; ++i) {
    StairStep s;
    s.index = static_cast<std::uint32_t>(i);
    s.rise = i == 0 ? 0.172f : 0.168f;
    s.run = i + 1 < count ? 0.281f : std::numeric_limits<float>::quiet_NaN();
    s.nosing_start = point(ahead + 0.281 * i, -0.5, 0.17 * i);
    s.nosing_end = point(ahead + 0.281 * i, 0.5, 0.17 * i);
    model.steps.push_back(s);
  }
  return model;
}

TEST(StepLabelText, IndexRiseAndRunInMillimetres) {
  StairStep step;
  step.index = 2;
  step.rise = 0.1724f;
  step.run = 0.2806f;
  EXPECT_EQ(stepLabelText(step), "step 2: rise 172 mm, run 281 mm");
  step.run = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(stepLabelText(step), "step 2: rise 172 mm, run -");
}

TEST(StepLabelMarkers, ClearFirstThenOneLabelPerStepWithTheInputStamp) {
  const StairModel model = stair("base_link", 2, 0.0);
  visualization_msgs::MarkerArray markers;
  buildStepLabelMarkers(model, nullptr, markers);
  ASSERT_EQ(markers.markers.size(), 3u);
  EXPECT_EQ(markers.markers[0].action, Marker::DELETEALL);
  EXPECT_EQ(markers.markers[0].header.stamp, kStamp);
  for (int i = 0; i < 2; ++i) {
    const Marker& label = markers.markers[1 + i];
    EXPECT_EQ(label.ns, "step_labels");
    EXPECT_EQ(label.id, i);
    EXPECT_EQ(label.type, Marker::TEXT_VIEW_FACING);
    EXPECT_EQ(label.action, Marker::ADD);
    EXPECT_EQ(label.header.frame_id, "base_link");
    EXPECT_EQ(label.header.stamp, kStamp);
    EXPECT_GT(label.scale.z, 0.0);
    EXPECT_DOUBLE_EQ(label.pose.orientation.w, 1.0);
  }
  EXPECT_EQ(markers.markers[1].text, "step 0: rise 172 mm, run 281 mm");
  EXPECT_EQ(markers.markers[2].text, "step 1: rise 168 mm, run -");
  // Centred on the nosing, just under it and a little in front (downstairs, -x): over the
  // riser below it.
  for (int i = 0; i < 2; ++i) {
    const Marker& label = markers.markers[1 + i];
    EXPECT_LT(label.pose.position.x, 0.281 * i);
    EXPECT_GT(label.pose.position.x, 0.281 * i - 0.05);
    EXPECT_NEAR(label.pose.position.y, 0.0, 1e-9);
    EXPECT_LT(label.pose.position.z, 0.17 * i - 0.5 * label.scale.z);
    EXPECT_GT(label.pose.position.z, 0.17 * i - label.scale.z);
  }
}

TEST(StepLabelMarkers, TrackedStairInItsFrameAboveItsNosings) {
  const StairModel model = stair("base_link", 2, 0.0);
  // The tracked stair in odom, one step more, 2 m ahead.
  const StairModel tracked = stair("odom", 3, 2.0);

  visualization_msgs::MarkerArray markers;
  buildStepLabelMarkers(model, &tracked, markers);
  ASSERT_EQ(markers.markers.size(), 1u + 2u + 3u);
  for (int i = 0; i < 3; ++i) {
    const Marker& label = markers.markers[3 + i];
    EXPECT_EQ(label.ns, "tracked_step_labels");
    EXPECT_EQ(label.id, i);
    EXPECT_EQ(label.header.frame_id, "odom");
    EXPECT_EQ(label.header.stamp, kStamp);
    // Centred on the nosing, just above it (over the tread's front edge).
    EXPECT_NEAR(label.pose.position.x, 2.0 + 0.281 * i, 1e-9);
    EXPECT_NEAR(label.pose.position.y, 0.0, 1e-9);
    EXPECT_GT(label.pose.position.z, 0.17 * i + 0.5 * label.scale.z);
    EXPECT_LT(label.pose.position.z, 0.17 * i + label.scale.z);
  }
  EXPECT_EQ(markers.markers[5].text, "step 2: rise 168 mm, run -");
}

TEST(StepLabelMarkers, OnlyTheClearWhenTheStairIsGone) {
  const StairModel nothing = stair("base_link", 0, 0.0);
  const StairModel tracked_nothing = stair("odom", 0, 0.0);
  visualization_msgs::MarkerArray markers;
  buildStepLabelMarkers(nothing, &tracked_nothing, markers);
  ASSERT_EQ(markers.markers.size(), 1u);
  EXPECT_EQ(markers.markers[0].action, Marker::DELETEALL);
  EXPECT_EQ(markers.markers[0].header.stamp, kStamp);
}

TEST(StepLabelMarkers, StepsWithoutANosingGetNoLabel) {
  StairModel model = stair("base_link", 2, 0.0);
  model.steps[0].nosing_end.x = std::numeric_limits<double>::quiet_NaN();
  visualization_msgs::MarkerArray markers;
  buildStepLabelMarkers(model, nullptr, markers);
  ASSERT_EQ(markers.markers.size(), 2u);
  EXPECT_EQ(markers.markers[1].id, 1);
}

TEST(StepLabelMarkers, LiftedAlongTheStairsUpNotTheFramesZ) {
  // A stair in a camera's optical frame: the stair frame's z (up) is the camera's -y, its x
  // (upstairs) the camera's z. Per frame the label goes down (+y) and towards the camera (-z).
  StairModel model = stair("camera_color_optical_frame", 1, 0.0);
  model.stair_pose.orientation.w = 0.5;
  model.stair_pose.orientation.x = 0.5;
  model.stair_pose.orientation.y = -0.5;
  model.stair_pose.orientation.z = 0.5;
  model.steps[0].nosing_start = point(-0.5, 0.0, 1.0);
  model.steps[0].nosing_end = point(0.5, 0.0, 1.0);
  visualization_msgs::MarkerArray markers;
  buildStepLabelMarkers(model, &model, markers);
  ASSERT_EQ(markers.markers.size(), 3u);
  const geometry_msgs::Point& below = markers.markers[1].pose.position;
  EXPECT_NEAR(below.x, 0.0, 1e-9);
  EXPECT_GT(below.y, 0.5 * markers.markers[1].scale.z);
  EXPECT_LT(below.z, 1.0);
  const geometry_msgs::Point& above = markers.markers[2].pose.position;
  EXPECT_NEAR(above.x, 0.0, 1e-9);
  EXPECT_LT(above.y, -0.5 * markers.markers[2].scale.z);
  EXPECT_NEAR(above.z, 1.0, 1e-9);
}

}  // namespace
}  // namespace stairnet_ros
