#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/scene.hpp"

namespace stairnet {
namespace synth {

// Z-buffer rasterizer for the scene's planar faces. Each face is clipped at the near plane,
// projected, and scan-converted over the pixel centres it covers; a pixel's depth is the exact
// intersection of its ray with the face's plane (1/z is affine in (u, v) over a plane, so it is
// evaluated, not interpolated between vertices). Back faces are skipped: every solid is closed.
class Rasterizer {
 public:
  static constexpr double kNearPlane = 0.05;  // metres

  // depth: CV_32F metres along the optical axis (0 = nothing hit); face_index: CV_16U,
  // index + 1 of the visible face (0 = nothing). Both are reallocated only on a size change.
  void render(const Scene& scene, const CameraView& view, cv::Mat& depth, cv::Mat& face_index);

 private:
  cv::Mat inverse_depth_;
  // Per face, 1/z = a*u + b*v + c (unused for faces that were skipped).
  std::vector<Eigen::Vector3d> plane_coefficients_;
};

// Per-pixel ground-truth labels from the face map: surface class (SurfaceClass values) and
// step id (1-based, 0 = not a step), both CV_8U.
void labelPixels(const Scene& scene, const cv::Mat& face_index, cv::Mat& class_mask,
                 cv::Mat& step_mask);

}  // namespace synth
}  // namespace stairnet
