#include "nosing_lines.hpp"

#include <algorithm>
#include <cmath>

namespace stairnet {
namespace stair_passes {
namespace {

constexpr int kLineSamples = 9;

// Where the line's sample rays meet the tread's plane: their mean x (stair frame) and spread,
// and their lateral range; false unless every ray meets it in front of the camera.
bool lineOnTread(const Eigen::Vector3d* rays, const Plane& plane, const FrameGeometry& frame,
                 const Axes& axes, double& mean, double& spread, double& y_min, double& y_max) {
  double sum = 0.0, sum_sq = 0.0;
  y_min = 1e9;
  y_max = -1e9;
  int valid = 0;
  for (int s = 0; s < kLineSamples; ++s) {
    const double t = plane.rayParameter(frame.camera_centre, rays[s]);
    if (!(t > 0.0)) continue;
    const Eigen::Vector3d q = axes.toFrame(frame.camera_centre + t * rays[s]);
    sum += q.x();
    sum_sq += q.x() * q.x();
    y_min = std::min(y_min, q.y());
    y_max = std::max(y_max, q.y());
    ++valid;
  }
  if (valid < kLineSamples) return false;
  mean = sum / valid;
  spread = std::sqrt(std::max(0.0, sum_sq / valid - mean * mean));
  return true;
}

}  // namespace

Eigen::Vector2d depthPixelOf(const StairObservation& observation, const cv::Point2f& point) {
  const PinholeIntrinsics& k = observation.intrinsics;
  const cv::Size line_size =
      observation.line_image_size.area() > 0 ? observation.line_image_size : k.size();
  return Eigen::Vector2d(point.x * (static_cast<double>(k.width) / line_size.width) - 0.5,
                         point.y * (static_cast<double>(k.height) / line_size.height) - 0.5);
}

void convexSplitLines(const StairModelParams& params, const StairObservation& observation,
                      std::vector<ImageLine>& out) {
  out.clear();
  if (!params.use_split_lines || observation.lines == nullptr) return;
  for (const StairLine& line : *observation.lines) {
    if (line.type != LineType::kConvex) continue;
    const Eigen::Vector2f a = depthPixelOf(observation, line.start).cast<float>();
    const Eigen::Vector2f b = depthPixelOf(observation, line.end).cast<float>();
    const Eigen::Vector2f direction = b - a;
    if (!(direction.norm() > 1e-3f) || !direction.allFinite()) continue;
    ImageLine split;
    split.point = a;
    split.normal = Eigen::Vector2f(-direction.y(), direction.x()).normalized();
    out.push_back(split);
  }
}

void refineNosingsWithLines(const StairModelParams& params, const StairObservation& observation,
                            const FrameGeometry& frame, const Axes& axes,
                            const MeasuredSurfaces& surfaces, std::vector<StepBuild>& steps) {
  if (!params.use_lines || observation.lines == nullptr) return;
  const PinholeIntrinsics& k = observation.intrinsics;
  const Eigen::Matrix3d rotation = observation.target_from_camera.linear();
  Eigen::Vector3d rays[kLineSamples];
  for (const StairLine& line : *observation.lines) {
    if (line.type != LineType::kConvex) continue;
    const Eigen::Vector2d start = depthPixelOf(observation, line.start);
    const Eigen::Vector2d end = depthPixelOf(observation, line.end);
    for (int s = 0; s < kLineSamples; ++s) {
      const Eigen::Vector2d pixel = start + ((s + 0.5) / kLineSamples) * (end - start);
      rays[s] =
          rotation * Eigen::Vector3d((pixel.x() - k.cx) / k.fx, (pixel.y() - k.cy) / k.fy, 1.0);
    }
    int best = -1;
    double best_distance = params.line_match_distance, best_x = 0.0;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (steps[i].tread < 0) continue;
      const Plane& plane = surfaces.treads[static_cast<std::size_t>(steps[i].tread)].fit.plane;
      double mean = 0.0, spread = 0.0, y_min = 0.0, y_max = 0.0;
      if (!lineOnTread(rays, plane, frame, axes, mean, spread, y_min, y_max)) continue;
      const bool overlaps = y_max > steps[i].y_low && y_min < steps[i].y_high;
      const double distance = std::abs(mean - steps[i].nosing_x);
      if (overlaps && spread < params.line_match_distance && distance < best_distance) {
        best = static_cast<int>(i);
        best_distance = distance;
        best_x = mean;
      }
    }
    if (best < 0) continue;
    StepBuild& step = steps[static_cast<std::size_t>(best)];
    step.nosing_x = step.nosing_valid ? 0.5 * (step.nosing_x + best_x) : best_x;
    step.nosing_stddev = std::max(step.nosing_stddev, 0.5 * best_distance);
    step.nosing_valid = true;
    step.nosing_from_line = true;
  }
}

}  // namespace stair_passes
}  // namespace stairnet
