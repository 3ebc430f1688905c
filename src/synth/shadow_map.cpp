#include "stairnet/synth/shadow_map.hpp"

#include <algorithm>
#include <cmath>

namespace stairnet {
namespace synth {

void ShadowMap::build(const Scene& scene, const CameraView& view, const cv::Mat& depth,
                      const Eigen::Vector3d& light_direction) {
  // Bounding sphere of the visible points, from every 8th pixel.
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e300), high = -low;
  int seen = 0;
  for (int v = 0; v < depth.rows; v += 8) {
    const float* z_row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; u += 8) {
      if (z_row[u] <= 0.0f) continue;
      const Eigen::Vector3d point = view.stair_from_camera * (z_row[u] * view.ray(u, v));
      low = low.cwiseMin(point);
      high = high.cwiseMax(point);
      ++seen;
    }
  }
  depth_.release();
  if (seen == 0) return;
  const Eigen::Vector3d centre = 0.5 * (low + high);
  const double radius = std::max(0.25, 0.5 * (high - low).norm());
  // Far enough that the rays are nearly parallel, beyond every face of the scene.
  const double distance = 40.0 * radius + 50.0;
  const Eigen::Vector3d light = light_direction.normalized();
  const Eigen::Vector3d forward = -light;
  const Eigen::Vector3d helper =
      std::fabs(forward.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d right = forward.cross(helper).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d stair_from_light;
  stair_from_light << right, down, forward;
  light_view_.stair_from_camera.linear() = stair_from_light;
  light_view_.stair_from_camera.translation() = centre + distance * light;
  const double focal = 0.5 * kSize * (distance - radius) / radius;
  light_view_.intrinsics.fx = light_view_.intrinsics.fy = focal;
  light_view_.intrinsics.cx = light_view_.intrinsics.cy = 0.5 * (kSize - 1);
  light_view_.intrinsics.width = light_view_.intrinsics.height = kSize;
  rasterizer_.render(scene, light_view_, depth_, face_index_);

  const Eigen::Isometry3d light_from_stair = light_view_.stair_from_camera.inverse();
  rotation_ = light_from_stair.linear().cast<float>();
  translation_ = light_from_stair.translation().cast<float>();
  fx_ = fy_ = static_cast<float>(focal);
  cx_ = cy_ = static_cast<float>(light_view_.intrinsics.cx);
  texel_ = static_cast<float>(distance / focal);
}

bool ShadowMap::lit(const Eigen::Vector3f& point_stair, float bias) const {
  if (depth_.empty()) return true;
  const Eigen::Vector3f q = rotation_ * point_stair + translation_;
  if (q.z() <= 0.0f) return true;
  const int u = static_cast<int>(std::lround(fx_ * q.x() / q.z() + cx_));
  const int v = static_cast<int>(std::lround(fy_ * q.y() / q.z() + cy_));
  if (u < 0 || v < 0 || u >= depth_.cols || v >= depth_.rows) return true;
  const float blocker = depth_.at<float>(v, u);
  return blocker <= 0.0f || q.z() <= blocker + bias;
}

}  // namespace synth
}  // namespace stairnet
