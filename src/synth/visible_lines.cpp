#include "stairnet/synth/visible_lines.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stairnet/synth/rasterizer.hpp"

namespace stairnet {
namespace synth {

double GroundTruthLine::length() const {
  return std::hypot(double(line.end.x) - line.start.x, double(line.end.y) - line.start.y);
}

std::vector<StairLine> asStairLines(const std::vector<GroundTruthLine>& lines) {
  std::vector<StairLine> result;
  result.reserve(lines.size());
  for (const GroundTruthLine& truth : lines) {
    StairLine line;
    line.type = truth.line.type;
    line.start = truth.line.start;
    line.end = truth.line.end;
    line.slope = (line.end.x != line.start.x)
                     ? (double(line.end.y) - line.start.y) / (double(line.end.x) - line.start.x)
                     : 0.0;
    line.intercept = line.start.y - line.slope * line.start.x;
    line.confidence = 1.0f;
    result.push_back(line);
  }
  return result;
}

namespace {

// Liang-Barsky: clips the parameter range [t0, t1] of p0 + t (p1 - p0) to a rectangle.
bool clipToRectangle(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, double x_min,
                     double x_max, double y_min, double y_max, double& t0, double& t1) {
  const Eigen::Vector2d d = p1 - p0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {p0.x() - x_min, x_max - p0.x(), p0.y() - y_min, y_max - p0.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  return true;
}

// The edge is visible at `pixel` when the pixel it falls in shows nothing nearer than the edge
// (no occluder) and one of the edge's own step surfaces is seen within a pixel of it. The second
// test rejects edges that only graze past an occluder's silhouette, where the far background
// beyond the silhouette would otherwise pass for the edge.
bool sampleVisible(const cv::Mat& depth, const cv::Mat& step_mask, const Eigen::Vector2d& pixel,
                   double edge_z, double tolerance, int step) {
  const int u = std::clamp(static_cast<int>(std::lround(pixel.x())), 0, depth.cols - 1);
  const int v = std::clamp(static_cast<int>(std::lround(pixel.y())), 0, depth.rows - 1);
  const float z = depth.at<float>(v, u);
  if (z > 0.0f && z < edge_z - tolerance) return false;
  for (int dv = -1; dv <= 1; ++dv) {
    const std::uint8_t* steps = step_mask.ptr<std::uint8_t>(std::clamp(v + dv, 0, depth.rows - 1));
    for (int du = -1; du <= 1; ++du) {
      if (steps[std::clamp(u + du, 0, depth.cols - 1)] == step) return true;
    }
  }
  return false;
}

void addVisiblePieces(const Segment3& edge_stair, LineType type, int step,
                      const Eigen::Isometry3d& camera_from_stair, const CameraView& view,
                      const cv::Mat& depth, const cv::Mat& step_mask,
                      const LineVisibilitySettings& settings, std::vector<GroundTruthLine>& lines) {
  Eigen::Vector3d a = camera_from_stair * edge_stair.start;
  Eigen::Vector3d b = camera_from_stair * edge_stair.end;
  const double near = Rasterizer::kNearPlane;
  if (a.z() < near && b.z() < near) return;
  if (a.z() < near) a = a + (near - a.z()) / (b.z() - a.z()) * (b - a);
  if (b.z() < near) b = b + (near - b.z()) / (a.z() - b.z()) * (a - b);
  const Eigen::Vector2d pa = view.project(a), pb = view.project(b);
  const int width = view.intrinsics.width, height = view.intrinsics.height;
  // Pixel-index coordinates: the image spans [-0.5, size - 0.5].
  double t0 = 0.0, t1 = 1.0;
  if (!clipToRectangle(pa, pb, -0.5, view.intrinsics.width - 0.5, -0.5,
                       view.intrinsics.height - 0.5, t0, t1)) {
    return;
  }
  const double length = (pb - pa).norm() * (t1 - t0);
  if (length < settings.min_length_px) return;
  const int samples = static_cast<int>(std::ceil(length / settings.sample_step_px)) + 1;
  const double inv_za = 1.0 / a.z(), inv_zb = 1.0 / b.z();
  bool in_run = false;
  Eigen::Vector2d run_start, run_end;
  auto finish_run = [&]() {
    if (in_run && (run_end - run_start).norm() >= settings.min_length_px) {
      GroundTruthLine line;
      line.line.type = type;
      line.step = step;
      // Continuous coordinates (pixel index + 0.5), clamped against rounding past the border.
      const auto continuous = [&](const Eigen::Vector2d& point) {
        return cv::Point2f(static_cast<float>(std::clamp(point.x() + 0.5, 0.0, double(width))),
                           static_cast<float>(std::clamp(point.y() + 0.5, 0.0, double(height))));
      };
      cv::Point2f p = continuous(run_start), q = continuous(run_end);
      if (p.x > q.x || (p.x == q.x && p.y > q.y)) std::swap(p, q);
      line.line.start = p;
      line.line.end = q;
      lines.push_back(line);
    }
    in_run = false;
  };
  for (int i = 0; i < samples; ++i) {
    const double t = t0 + (t1 - t0) * i / (samples - 1);
    const Eigen::Vector2d pixel = pa + t * (pb - pa);
    // 1/z is affine along the projected segment.
    const double edge_z = 1.0 / ((1.0 - t) * inv_za + t * inv_zb);
    const double tolerance = settings.depth_tolerance_abs + settings.depth_tolerance_rel * edge_z;
    if (sampleVisible(depth, step_mask, pixel, edge_z, tolerance, step)) {
      if (!in_run) run_start = pixel;
      run_end = pixel;
      in_run = true;
    } else {
      finish_run();
    }
  }
  finish_run();
}

}  // namespace

void extractVisibleLines(const StairGeometry& geometry, const CameraView& view,
                         const cv::Mat& depth, const cv::Mat& step_mask,
                         const LineVisibilitySettings& settings,
                         std::vector<GroundTruthLine>& lines) {
  if (depth.type() != CV_32F || step_mask.type() != CV_8U || depth.size() != step_mask.size() ||
      depth.size() != view.intrinsics.size()) {
    throw std::invalid_argument(
        "extractVisibleLines: expected CV_32F depth and CV_8U step mask of the camera's size");
  }
  lines.clear();
  const Eigen::Isometry3d camera_from_stair = view.stair_from_camera.inverse();
  for (const StepGeometry& step : geometry.steps) {
    addVisiblePieces(step.nosing, LineType::kConvex, step.index, camera_from_stair, view, depth,
                     step_mask, settings, lines);
    if (step.open_riser) continue;  // no riser, so no inner corner at its foot
    addVisiblePieces(step.concave, LineType::kConcave, step.index, camera_from_stair, view, depth,
                     step_mask, settings, lines);
  }
}

}  // namespace synth
}  // namespace stairnet
