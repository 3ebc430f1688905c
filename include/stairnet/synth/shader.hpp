#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/scene.hpp"
#include "stairnet/synth/shadow_map.hpp"

namespace stairnet {
namespace synth {

// Colours the rasterized faces: procedural albedo times Lambert-like light (ambient + diffuse *
// max(0, n . l), dimmed with distance). Produces the noise-free BGR image. With
// appearance.sun_shadows the diffuse term is shadowed by the scene; with the headlamp lighting
// the light sits at the camera (l towards the camera, per pixel).
class Shader {
 public:
  // bgr: CV_8UC3, reallocated only on a size change.
  void shade(const Scene& scene, const CameraView& view, const Appearance& appearance,
             const cv::Mat& depth, const cv::Mat& face_index, cv::Mat& bgr);

 private:
  struct FaceShading {
    float light = 1.0f;
    float ambient = 1.0f;      // the light in shadow
    float shadow_bias = 0.0f;  // metres, 0 = never tested (faces turned away from the sun)
    // Texture coordinate = base + z * (dx * rx + dy * ry + dz), (rx, ry, 1) the pixel's ray.
    float s_base = 0.0f, s_dx = 0.0f, s_dy = 0.0f, s_dz = 0.0f;
    float t_base = 0.0f, t_dx = 0.0f, t_dy = 0.0f, t_dz = 0.0f;
    float trim_begin = 0.0f, trim_end = 0.0f;
    Eigen::Vector3f camera_normal = Eigen::Vector3f::UnitZ();
    const MaterialSpec* material = nullptr;
    const MaterialSpec* trim = nullptr;
  };
  std::vector<FaceShading> faces_;
  ShadowMap shadow_map_;
};

}  // namespace synth
}  // namespace stairnet
