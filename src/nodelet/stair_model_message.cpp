#include "stairnet_ros/stair_model_message.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

#include "stairnet_ros/message_conversions.hpp"

namespace stairnet_ros {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

float toFloat(double v) { return static_cast<float>(v); }

geometry_msgs::Point nanPoint() {
  return toPoint(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
}

void toPolygon(const std::array<Eigen::Vector3d, 4>& corners, geometry_msgs::Polygon& polygon) {
  polygon.points.resize(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    polygon.points[i].x = static_cast<float>(corners[i].x());
    polygon.points[i].y = static_cast<float>(corners[i].y());
    polygon.points[i].z = static_cast<float>(corners[i].z());
  }
}

void fillTimings(const StairModelTimings& timings, StairModel& model) {
  model.inference_ms = static_cast<float>(timings.inference_ms);
  model.postprocess_ms = static_cast<float>(timings.postprocess_ms);
  model.latency_ms = static_cast<float>(timings.latency_ms);
  model.overhead_cpu_ms = static_cast<float>(timings.overhead_cpu_ms);
}

// Without the 3D stair model on this frame: geometry not estimated.
void fillNotEstimated(StairModel& model) {
  model.direction = StairModel::DIRECTION_UNKNOWN;
  model.gravity_aligned = false;
  model.step_count = 0;
  model.mean_rise = kNaNf;
  model.mean_run = kNaNf;
  model.width = kNaNf;
  model.mean_rise_stddev = kNaNf;
  model.mean_run_stddev = kNaNf;
  model.distance_to_first_step = kNaNf;
  model.stair_pose.position = nanPoint();
  model.stair_pose.orientation.w = 1.0;
}

}  // namespace

void fillStairModel(const stairnet::FrameResult& result, const std_msgs::Header& header,
                    const StairModelTimings& timings, StairModel& model) {
  model = StairModel();
  model.header = header;
  const std::vector<stairnet::StairLine>& lines = result.detection.lines;
  model.lines.reserve(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const stairnet::StairLine& line = lines[i];
    StairLine out;
    out.type = line.type == stairnet::LineType::kConvex ? StairLine::CONVEX : StairLine::CONCAVE;
    out.confidence = line.confidence;
    out.cell_count = static_cast<std::uint32_t>(std::max(line.cell_count, 0));
    out.image_start = toPoint(line.start);
    out.image_end = toPoint(line.end);
    const bool have_ends = i < result.line_endpoints.size();
    out.start = have_ends ? toPoint(result.line_endpoints[i].start) : nanPoint();
    out.end = have_ends ? toPoint(result.line_endpoints[i].end) : nanPoint();
    model.lines.push_back(out);
  }
  model.detected = result.detected;
  model.confidence = result.confidence;
  if (result.has_stair_model) {
    fillGeometryFields(result.stair, model);
    fillFootholdFields(result.footholds, model);
  } else {
    fillNotEstimated(model);
  }
  const stairnet::SurfaceClouds& clouds = result.clouds();
  model.riser_point_count = static_cast<std::uint32_t>(clouds.riser.size());
  model.tread_point_count = static_cast<std::uint32_t>(clouds.tread.size());
  fillTimings(timings, model);
}

void fillTrackedStairModel(const stairnet::FrameResult& result, const std_msgs::Header& header,
                           const StairModelTimings& timings, StairModel& model) {
  model = StairModel();
  model.header = header;
  // Also without a tracked stair: NaN geometry and an identity pose, as per frame.
  fillGeometryFields(result.tracked_stair, model);
  if (result.has_tracked_stair) {
    fillFootholdFields(result.tracked_footholds, model);
    model.source = StairModel::SOURCE_NONE;
    for (StairStep& step : model.steps) step.source = StairStep::SOURCE_NONE;
    model.detected = true;
    model.confidence = toFloat(result.tracked_stair.confidence);
  }
  fillTimings(timings, model);
}

void fillGeometryFields(const stairnet::StairEstimate& e, StairModel& model) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  model.stair_id = e.stair_id;
  model.gravity_aligned = e.gravity_aligned;
  model.direction = static_cast<std::uint8_t>(e.direction);
  model.step_count = static_cast<std::uint32_t>(e.step_count);
  model.mean_rise = e.detected ? toFloat(e.mean_rise) : nan;
  model.mean_run = e.detected ? toFloat(e.mean_run) : nan;
  model.width = e.detected ? toFloat(e.width) : nan;
  model.mean_rise_stddev = e.detected ? toFloat(e.mean_rise_stddev) : nan;
  model.mean_run_stddev = e.detected ? toFloat(e.mean_run_stddev) : nan;
  model.distance_to_first_step = e.detected ? toFloat(e.distance_to_first_step) : nan;
  if (e.detected) {
    model.stair_pose.position = toPoint(e.stair_pose.translation());
    const Eigen::Quaterniond q(e.stair_pose.linear());
    model.stair_pose.orientation.x = q.x();
    model.stair_pose.orientation.y = q.y();
    model.stair_pose.orientation.z = q.z();
    model.stair_pose.orientation.w = q.w();
  } else {
    model.stair_pose = geometry_msgs::Pose();
    model.stair_pose.orientation.w = 1.0;
  }
  model.source = static_cast<std::uint8_t>(e.detected ? e.source : stairnet::EvidenceSource::kNone);
  model.drop_off = e.detected && e.drop_off;
  model.drop_edge_start = toPoint(
      model.drop_off ? e.drop_edge_start : Eigen::Vector3d::Constant(stairnet::kNotEstimated));
  model.drop_edge_end = toPoint(
      model.drop_off ? e.drop_edge_end : Eigen::Vector3d::Constant(stairnet::kNotEstimated));
  model.drop_height = model.drop_off ? toFloat(e.drop_height) : nan;
  model.steps.clear();
  if (!e.detected) return;
  for (const stairnet::StairStepEstimate& s : e.steps) {
    StairStep step;
    step.index = static_cast<std::uint32_t>(s.index);
    step.rise = toFloat(s.rise);
    step.run = toFloat(s.run);
    step.width = toFloat(s.width);
    step.rise_stddev = toFloat(s.rise_stddev);
    step.run_stddev = toFloat(s.run_stddev);
    step.width_stddev = toFloat(s.width_stddev);
    step.nosing_start = toPoint(s.nosing_start);
    step.nosing_end = toPoint(s.nosing_end);
    if (s.has_tread) {
      const Eigen::Vector4d c = s.tread_plane.coefficients();
      for (int i = 0; i < 4; ++i) step.tread_plane[static_cast<std::size_t>(i)] = c[i];
    }
    if (s.has_riser) {
      const Eigen::Vector4d c = s.riser_plane.coefficients();
      for (int i = 0; i < 4; ++i) step.riser_plane[static_cast<std::size_t>(i)] = c[i];
    }
    step.tread_point_count = static_cast<std::uint32_t>(s.tread_point_count);
    step.riser_point_count = static_cast<std::uint32_t>(s.riser_point_count);
    step.source = static_cast<std::uint8_t>(s.source);
    model.steps.push_back(step);
  }
}

void fillFootholdFields(const std::vector<stairnet::Foothold>& footholds, StairModel& model) {
  for (std::size_t i = 0; i < model.steps.size(); ++i) {
    StairStep& step = model.steps[i];
    step.tread_polygon.points.clear();
    step.foothold.points.clear();
    step.foothold_centre_start = nanPoint();
    step.foothold_centre_end = nanPoint();
    step.foothold_depth = 0.0f;
    step.foothold_width = 0.0f;
    step.foothold_status = StairStep::FOOTHOLD_NO_TREAD;
    if (i >= footholds.size()) continue;
    const stairnet::Foothold& foothold = footholds[i];
    static_assert(static_cast<int>(stairnet::FootholdStatus::kBackEdgeHidden) ==
                          StairStep::FOOTHOLD_BACK_EDGE_HIDDEN &&
                      static_cast<int>(stairnet::FootholdStatus::kUncertain) ==
                          StairStep::FOOTHOLD_UNCERTAIN &&
                      static_cast<int>(stairnet::FootholdStatus::kNoDepthSupport) ==
                          StairStep::FOOTHOLD_NO_DEPTH_SUPPORT &&
                      static_cast<int>(stairnet::FootholdStatus::kNotSeen) ==
                          StairStep::FOOTHOLD_NOT_SEEN,
                  "FootholdStatus must match StairStep.msg");
    step.foothold_status = static_cast<std::uint8_t>(foothold.status);
    if (foothold.has_tread) toPolygon(foothold.tread_polygon, step.tread_polygon);
    if (!foothold.has_region) continue;
    toPolygon(foothold.region, step.foothold);
    step.foothold_centre_start = toPoint(foothold.centre_start);
    step.foothold_centre_end = toPoint(foothold.centre_end);
    step.foothold_depth = static_cast<float>(foothold.depth);
    step.foothold_width = static_cast<float>(foothold.width);
  }
}

}  // namespace stairnet_ros
