#include "stairnet_ros/foothold_markers.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "stairnet_ros/stair_model_message.hpp"
#include "stairnet_ros/stair_model_parameters.hpp"

namespace stairnet_ros {
namespace {

using stairnet::Foothold;
using stairnet::FootholdStatus;
using visualization_msgs::Marker;

std_msgs::Header header(const std::string& frame) {
  std_msgs::Header h;
  h.stamp = ros::Time(42.5);
  h.frame_id = frame;
  return h;
}

// Two hand-made steps in base_link (= the stair frame): a 0.28 m tread and a 0.10 m one, 1 m
// wide, edges exact.
stairnet::StairEstimate twoSteps() {
  stairnet::StairEstimate e;
  e.detected = true;
  e.step_count = 2;
  e.mean_rise = 0.17;
  for (int i = 0; i < 2; ++i) {
    stairnet::StairStepEstimate s;
    s.index = i;
    s.rise = 0.17;
    s.run = i == 0 ? 0.28 : 0.10;
    s.nosing_start = Eigen::Vector3d(0.28 * i, -0.5, 0.17 * i);
    s.nosing_end = Eigen::Vector3d(0.28 * i, 0.5, 0.17 * i);
    s.nosing_stddev = s.back_stddev = s.start_side_stddev = s.end_side_stddev = 0.0;
    e.steps.push_back(s);
  }
  return e;
}

TEST(FootholdMessage, StepFieldsAndMarkersFromAKnownEstimate) {
  const stairnet::StairEstimate estimate = twoSteps();
  std::vector<Foothold> footholds;
  stairnet::computeFootholds(estimate, stairnet::FootholdParams(), footholds);
  StairModel model;
  fillGeometryFields(estimate, model);
  fillFootholdFields(footholds, model);
  ASSERT_EQ(model.steps.size(), 2u);

  const StairStep& first = model.steps[0];
  EXPECT_EQ(first.foothold_status, StairStep::FOOTHOLD_OK);
  ASSERT_EQ(first.tread_polygon.points.size(), 4u);
  EXPECT_FLOAT_EQ(first.tread_polygon.points[2].x, 0.28f);
  EXPECT_FLOAT_EQ(first.tread_polygon.points[2].y, 0.5f);
  ASSERT_EQ(first.foothold.points.size(), 4u);
  // Front 0.04, back 0.03, sides 0.05 m.
  EXPECT_FLOAT_EQ(first.foothold.points[0].x, 0.04f);
  EXPECT_FLOAT_EQ(first.foothold.points[0].y, -0.45f);
  EXPECT_FLOAT_EQ(first.foothold.points[2].x, 0.25f);
  EXPECT_FLOAT_EQ(first.foothold.points[2].y, 0.45f);
  EXPECT_FLOAT_EQ(first.foothold.points[2].z, 0.0f);
  EXPECT_NEAR(first.foothold_centre_start.x, 0.145, 1e-9);
  EXPECT_NEAR(first.foothold_centre_end.y, 0.45, 1e-9);
  EXPECT_NEAR(first.foothold_depth, 0.21, 1e-6);
  EXPECT_NEAR(first.foothold_width, 0.9, 1e-6);

  // 0.10 - 0.07 = 0.03 m: flagged too shallow, the region still given.
  const StairStep& second = model.steps[1];
  EXPECT_EQ(second.foothold_status, StairStep::FOOTHOLD_TOO_SHALLOW);
  ASSERT_EQ(second.foothold.points.size(), 4u);
  EXPECT_FLOAT_EQ(second.foothold.points[0].x, 0.32f);
  EXPECT_FLOAT_EQ(second.foothold.points[0].z, 0.17f);

  visualization_msgs::MarkerArray markers;
  appendFootholdMarkers(footholds, header("base_link"), "footholds", markers);
  ASSERT_EQ(markers.markers.size(), 2u);
  const Marker& regions = markers.markers[0];
  const Marker& centres = markers.markers[1];
  EXPECT_EQ(regions.ns, "footholds");
  EXPECT_EQ(regions.header.frame_id, "base_link");
  EXPECT_EQ(regions.header.stamp, ros::Time(42.5));
  EXPECT_EQ(regions.type, Marker::TRIANGLE_LIST);
  EXPECT_EQ(regions.action, Marker::ADD);
  ASSERT_EQ(regions.points.size(), 12u);  // two triangles per region
  ASSERT_EQ(regions.colors.size(), 12u);
  // Green where a foot fits, red where the tread is too shallow.
  EXPECT_GT(regions.colors[0].g, 0.5f);
  EXPECT_LT(regions.colors[0].r, 0.5f);
  EXPECT_GT(regions.colors[6].r, 0.5f);
  EXPECT_LT(regions.colors[6].g, 0.5f);
  EXPECT_NEAR(regions.points[0].x, 0.04, 1e-9);
  EXPECT_NEAR(regions.points[0].y, -0.45, 1e-9);
  EXPECT_EQ(centres.type, Marker::LINE_LIST);
  ASSERT_EQ(centres.points.size(), 4u);
  EXPECT_NEAR(centres.points[0].x, 0.145, 1e-9);
  EXPECT_NEAR(centres.points[3].y, 0.45, 1e-9);
}

TEST(FootholdMessage, NoRegionDeletesTheMarkersAndEmptiesTheFields) {
  stairnet::FootholdParams wide;
  wide.front_margin = 0.3;
  std::vector<Foothold> footholds;
  stairnet::computeFootholds(twoSteps(), wide, footholds);
  StairModel model;
  fillGeometryFields(twoSteps(), model);
  fillFootholdFields(footholds, model);
  for (const StairStep& step : model.steps) {
    EXPECT_EQ(step.foothold_status, StairStep::FOOTHOLD_EMPTY);
    EXPECT_TRUE(step.foothold.points.empty());
    EXPECT_EQ(step.tread_polygon.points.size(), 4u);
    EXPECT_TRUE(std::isnan(step.foothold_centre_start.x));
  }
  visualization_msgs::MarkerArray markers;
  appendFootholdMarkers(footholds, header("odom"), "tracked_footholds", markers);
  ASSERT_EQ(markers.markers.size(), 2u);
  for (const Marker& marker : markers.markers) EXPECT_EQ(marker.action, Marker::DELETE);
}

}  // namespace
}  // namespace stairnet_ros
