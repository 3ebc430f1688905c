#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/rasterizer.hpp"
#include "stairnet/synth/scene.hpp"

namespace stairnet {
namespace synth {

// Hard sunlight shadows: the scene's depth seen from far away along the light direction (a
// long-focus camera, so nearly parallel rays), covering what the main camera sees. A point is
// lit when nothing in the scene lies between it and the light.
class ShadowMap {
 public:
  static constexpr int kSize = 1024;  // texels per side

  // light_direction: unit vector from the surfaces towards the light, stair frame. The map
  // covers the points the view sees in `depth` (sampled on a coarse grid).
  void build(const Scene& scene, const CameraView& view, const cv::Mat& depth,
             const Eigen::Vector3d& light_direction);
  bool empty() const { return depth_.empty(); }
  // Whether the stair-frame point is lit; bias (metres) absorbs the map's texel size.
  bool lit(const Eigen::Vector3f& point_stair, float bias) const;
  // Size of one texel (metres) at the covered region.
  float texelSize() const { return texel_; }

 private:
  Rasterizer rasterizer_;
  CameraView light_view_;
  cv::Mat depth_, face_index_;
  Eigen::Matrix3f rotation_ = Eigen::Matrix3f::Identity();  // light camera from stair
  Eigen::Vector3f translation_ = Eigen::Vector3f::Zero();
  float fx_ = 1.0f, fy_ = 1.0f, cx_ = 0.0f, cy_ = 0.0f, texel_ = 0.0f;
};

}  // namespace synth
}  // namespace stairnet
