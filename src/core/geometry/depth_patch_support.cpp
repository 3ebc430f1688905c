#include "stairnet/geometry/depth_patch_support.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/depth_pixel.hpp"
#include "stairnet/geometry/depth_tolerance.hpp"

namespace stairnet {
namespace {

// A surface is seen only from its front: the camera at least this far in front of its plane.
constexpr double kMinViewDistance = 0.03;

}  // namespace

// The patch: coordinate kNormal = position, inside (along_min, along_max) along kAlong and
// (y_min, y_max) sideways, seen from the side `facing` (+1: the camera's coordinate kNormal is
// larger). Its alternative surface lies `separation` farther along kNormal.
template <int kNormal, int kAlong>
DepthPatchSupport::Support DepthPatchSupport::patchSupport(
    double position, double facing, double along_min, double along_max, double y_min, double y_max,
    double separation, const Edges& edges, std::vector<float>* positions,
    std::vector<float>* along_hits, std::vector<float>* along_passes) const {
  Support support;
  if (!(facing * (camera_[kNormal] - position) > kMinViewDistance)) return support;
  const auto plane = static_cast<float>(position);
  const auto side = static_cast<float>(facing);
  const auto along_lo = static_cast<float>(along_min), along_hi = static_cast<float>(along_max);
  const auto y_lo = static_cast<float>(y_min), y_hi = static_cast<float>(y_max);
  const auto apart = static_cast<float>(separation / min_separation_tolerances_);
  for (const Eigen::Vector3f& ray : rays_) {
    // Towards the plane from the camera's side.
    if (!(side * ray[kNormal] < 0.0f)) continue;
    // The ray meets the plane at t (in units of the ray; 1 = the measured point).
    const float t = (plane - camera_[kNormal]) / ray[kNormal];
    const float along = camera_[kAlong] + t * ray[kAlong];
    const float y = camera_.y() + t * ray.y();
    if (!(along > along_lo && along < along_hi && y > y_lo && y < y_hi)) continue;
    const float range2 = ray.squaredNorm();
    const float range = std::sqrt(range2);
    const auto tolerance = static_cast<float>(planeTolerance(range2));
    const float residual = (t - 1.0f) * range;
    // In front of the plane: an occluder (the step above hides a tread's back), no evidence.
    // Where the alternative (the tread one rise lower, the riser one run farther: separation /
    // |cos| along the ray) lies within the depth noise, the pixel cannot tell them apart.
    if (residual > tolerance || apart * range < tolerance * std::abs(ray[kNormal])) continue;
    ++support.candidates;
    if (residual >= -tolerance) {
      ++support.on_plane;
      // A point within the depth noise of a plane meeting the patch at an edge lies on both
      // (the floor in front of a riser meets it at its bottom).
      const float point_along = camera_[kAlong] + ray[kAlong];
      const float noise =
          std::max(static_cast<float>(edges.band), tolerance * std::abs(ray[kAlong]) / range);
      support.ambiguous += std::abs(point_along - static_cast<float>(edges.low)) <= noise ||
                           std::abs(point_along - static_cast<float>(edges.high)) <= noise;
      if (positions != nullptr) positions->push_back(camera_[kNormal] + ray[kNormal]);
      if (along_hits != nullptr) along_hits->push_back(along);
    } else if (along_passes != nullptr) {
      along_passes->push_back(along);
    }
  }
  return support;
}

DepthPatchSupport::Support DepthPatchSupport::treadSupport(double height, double x_min,
                                                           double x_max, double y_min, double y_max,
                                                           double separation, const Edges& risers,
                                                           std::vector<float>* heights,
                                                           std::vector<float>* fronts,
                                                           std::vector<float>* passing) const {
  // Seen from above.
  return patchSupport<2, 0>(height, 1.0, x_min, x_max, y_min, y_max, separation, risers, heights,
                            fronts, passing);
}

DepthPatchSupport::Support DepthPatchSupport::riserSupport(double position, double z_min,
                                                           double z_max, double y_min, double y_max,
                                                           double separation, const Edges& treads,
                                                           std::vector<float>* positions) const {
  // Seen from its downstairs side.
  return patchSupport<0, 2>(position, -1.0, z_min, z_max, y_min, y_max, separation, treads,
                            positions, nullptr, nullptr);
}

void DepthPatchSupport::sampleRays(const PinholeIntrinsics& intrinsics, const cv::Mat& depth,
                                   const Eigen::Isometry3d& camera_from_stair, const StepBox& box,
                                   double max_samples) {
  rays_.clear();
  point_weight_ = 1.0;
  const PinholeIntrinsics& k = intrinsics;
  // The image box of the predicted tread and riser (corners in front of the camera).
  double u_min = k.width, u_max = -1.0, v_min = k.height, v_max = -1.0;
  const double reach = box.reach;
  for (const double x :
       {box.nosing_x - reach, box.nosing_x + box.riser_offset, box.nosing_x + box.run + reach}) {
    for (const double z : {box.height, box.height - box.rise}) {
      for (const double y : {box.y_low, box.y_high}) {
        const Eigen::Vector3d p = camera_from_stair * Eigen::Vector3d(x, y, z);
        if (!(p.z() > 0.05)) continue;
        const double u = k.fx * p.x() / p.z() + k.cx;
        const double v = k.fy * p.y() / p.z() + k.cy;
        u_min = std::min(u_min, u);
        u_max = std::max(u_max, u);
        v_min = std::min(v_min, v);
        v_max = std::max(v_max, v);
      }
    }
  }
  const int col_begin = std::max(0, static_cast<int>(std::floor(u_min)));
  const int col_end =
      std::min(std::min(k.width, depth.cols), static_cast<int>(std::ceil(u_max)) + 1);
  const int row_begin = std::max(0, static_cast<int>(std::floor(v_min)));
  const int row_end =
      std::min(std::min(k.height, depth.rows), static_cast<int>(std::ceil(v_max)) + 1);
  if (col_end <= col_begin || row_end <= row_begin) return;
  const double area = static_cast<double>(col_end - col_begin) * (row_end - row_begin);
  const int grid = std::max(1, static_cast<int>(std::ceil(std::sqrt(area / max_samples))));
  point_weight_ = static_cast<double>(grid) * grid;
  const Eigen::Isometry3d stair_from_camera = camera_from_stair.inverse();
  const Eigen::Matrix3f rotation = stair_from_camera.linear().cast<float>();
  const auto inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  const auto cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  for (int v = row_begin; v < row_end; v += grid) {
    for (int u = col_begin; u < col_end; u += grid) {
      const float z = depthMetres(depth, u, v);
      if (std::isnan(z)) continue;
      // The camera is the ray's origin: the ray is the point relative to it, rotated.
      const Eigen::Vector3f camera_point((static_cast<float>(u) - cx) * inv_fx * z,
                                         (static_cast<float>(v) - cy) * inv_fy * z, z);
      rays_.push_back(rotation * camera_point);
    }
  }
}

}  // namespace stairnet
