#include "stairnet_ros/stair_model_message.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "stairnet/class_mask.hpp"
#include "stairnet_ros/message_conversions.hpp"

namespace stairnet_ros {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

geometry_msgs::Point imagePoint(cv::Point2f p) {
  geometry_msgs::Point point;
  point.x = p.x;
  point.y = p.y;
  point.z = 0.0;
  return point;
}

geometry_msgs::Point nanPoint() {
  geometry_msgs::Point point;
  point.x = point.y = point.z = kNaN;
  return point;
}

geometry_msgs::Point endpoint3d(const stairnet::DepthLookup& depth, cv::Point2f end,
                                cv::Point2f other, const StairModelParams& params) {
  const float z =
      depth.medianNearStart(end, other, params.endpoint_fraction, params.endpoint_window_radius);
  if (std::isnan(z)) {
    return nanPoint();
  }
  const cv::Point3f p = depth.backProject(end, z);
  geometry_msgs::Point point;
  point.x = p.x;
  point.y = p.y;
  point.z = p.z;
  return point;
}

void toPolygon(const std::array<Eigen::Vector3d, 4>& corners, geometry_msgs::Polygon& polygon) {
  polygon.points.resize(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    polygon.points[i].x = static_cast<float>(corners[i].x());
    polygon.points[i].y = static_cast<float>(corners[i].y());
    polygon.points[i].z = static_cast<float>(corners[i].z());
  }
}

}  // namespace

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
    static_assert(
        static_cast<int>(stairnet::FootholdStatus::kBackEdgeHidden) ==
                StairStep::FOOTHOLD_BACK_EDGE_HIDDEN &&
            static_cast<int>(stairnet::FootholdStatus::kUncertain) == StairStep::FOOTHOLD_UNCERTAIN,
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

double surfaceFraction(const cv::Mat& class_mask) {
  if (class_mask.empty()) {
    return 0.0;
  }
  // The two classes are adjacent values: one unsigned comparison per pixel, which vectorizes
  // (the two comparisons with || did not).
  static_assert(stairnet::kTread == stairnet::kRiser + 1, "surface classes must be adjacent");
  std::size_t surface = 0;
  for (int row = 0; row < class_mask.rows; ++row) {
    const std::uint8_t* classes = class_mask.ptr<std::uint8_t>(row);
    std::uint32_t row_surface = 0;
    for (int col = 0; col < class_mask.cols; ++col) {
      row_surface += static_cast<std::uint8_t>(classes[col] - stairnet::kRiser) <= 1 ? 1u : 0u;
    }
    surface += row_surface;
  }
  return static_cast<double>(surface) / class_mask.total();
}

void fillStairModel(const stairnet::Detection& detection, const stairnet::DepthLookup& depth,
                    const std_msgs::Header& header, const StairModelTimings& timings,
                    const StairModelParams& params, StairModel& model) {
  model.header = header;
  model.stair_id = 0;

  model.lines.clear();
  model.lines.reserve(detection.lines.size());
  float best_confidence = 0.0f;
  for (const stairnet::StairLine& line : detection.lines) {
    StairLine out;
    out.type = line.type == stairnet::LineType::kConvex ? StairLine::CONVEX : StairLine::CONCAVE;
    out.confidence = line.confidence;
    out.cell_count = static_cast<std::uint32_t>(std::max(line.cell_count, 0));
    out.image_start = imagePoint(line.start);
    out.image_end = imagePoint(line.end);
    if (depth.empty()) {
      out.start = nanPoint();
      out.end = nanPoint();
    } else {
      out.start = endpoint3d(depth, line.start, line.end, params);
      out.end = endpoint3d(depth, line.end, line.start, params);
    }
    best_confidence = std::max(best_confidence, line.confidence);
    model.lines.push_back(out);
  }

  const bool surface_seen = surfaceFraction(detection.class_mask) >= params.min_surface_fraction;
  model.detected = !detection.lines.empty() || surface_seen;
  // The strongest line; without lines the frame is at best a weak detection.
  model.confidence = best_confidence;

  // Geometry is the 3D stair model's job; until it runs on this frame: not estimated.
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
  model.stair_pose.orientation.x = 0.0;
  model.stair_pose.orientation.y = 0.0;
  model.stair_pose.orientation.z = 0.0;
  model.stair_pose.orientation.w = 1.0;
  model.steps.clear();

  model.riser_point_count = static_cast<std::uint32_t>(detection.clouds.riser.size());
  model.tread_point_count = static_cast<std::uint32_t>(detection.clouds.tread.size());

  model.inference_ms = static_cast<float>(timings.inference_ms);
  model.postprocess_ms = static_cast<float>(timings.postprocess_ms);
  model.latency_ms = static_cast<float>(timings.latency_ms);
  model.overhead_cpu_ms = static_cast<float>(timings.overhead_cpu_ms);
}

}  // namespace stairnet_ros
