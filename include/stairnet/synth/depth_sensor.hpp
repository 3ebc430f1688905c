#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/scene.hpp"

namespace stairnet {
namespace synth {

// D435i-like depth errors on top of the exact depth. Surfaces whose material has a
// depth_dropout (shiny metal, glossy paint) lose pixels with that probability.
struct DepthSensorSettings {
  double min_range = 0.2;  // metres; closer or farther reads 0 (invalid)
  double max_range = 6.0;
  double noise_k = 2.0;  // sigma_z = 0.001 * k * z^2 (metres)
  // A neighbour whose depth differs by more than edge_abs + edge_rel * z marks a depth edge:
  // no valid depth there, and up to max_shadow_px more pixels invalid on the far side left of
  // a near object (the stereo shadow).
  double edge_abs = 0.02;
  double edge_rel = 0.04;
  int max_shadow_px = 3;
  // Surfaces darker than this grey level (noise-free image) lose their depth with this
  // probability (no texture for the stereo matcher).
  double dark_level = 14.0;
  double dark_dropout = 0.85;
  // Surfaces seen at a grazing angle (|cos| below this) read invalid.
  double grazing_cosine = 0.08;
  double speckle_dropout = 0.002;
  // Off by default: the share of depth-edge pixels that read a depth between the two sides
  // (flying pixels) instead of none; disparity quantization in pixels of a stereo pair with
  // focal * baseline = stereo_focal_baseline (px m; the D435's 1/8 px at ~383 px and 50 mm).
  double flying_pixels = 0.0;
  double disparity_step_px = 0.0;
  double stereo_focal_baseline = 19.2;
};

class DepthSensor {
 public:
  // clean_depth: CV_32F metres (0 = nothing); clean_bgr: the noise-free CV_8UC3 image;
  // face_index: the rasterizer's CV_16U face map. depth_mm: CV_16U millimetres, 0 = invalid,
  // reallocated only on a size change. The same seed gives the same noise.
  void simulate(const cv::Mat& clean_depth, const cv::Mat& clean_bgr, const cv::Mat& face_index,
                const Scene& scene, const CameraView& view, const DepthSensorSettings& settings,
                std::uint64_t seed, cv::Mat& depth_mm);

 private:
  std::vector<Eigen::Vector3f> camera_normals_;
  std::vector<float> dropouts_;
};

}  // namespace synth
}  // namespace stairnet
