#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/color_sensor.hpp"
#include "stairnet/synth/depth_sensor.hpp"
#include "stairnet/synth/rasterizer.hpp"
#include "stairnet/synth/scene.hpp"
#include "stairnet/synth/scene_parameters.hpp"
#include "stairnet/synth/shader.hpp"
#include "stairnet/synth/visible_lines.hpp"

namespace stairnet {
namespace synth {

// One rendered RGB-D frame with its exact ground truth. World = odom: for a single frame,
// the frame of a robot standing under the camera (origin on the floor, x = heading, z up).
struct SyntheticFrame {
  SceneParameters parameters;
  CameraView view;  // intrinsics and the optical frame in the stair frame
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();  // optical frame
  StairGeometry geometry;                                               // incl. world_from_stair

  cv::Mat bgr;          // CV_8UC3, with blur and sensor noise
  cv::Mat depth_mm;     // CV_16U millimetres, D435i-like errors, 0 = invalid
  cv::Mat clean_depth;  // CV_32F metres, exact, 0 = nothing hit
  cv::Mat class_mask;   // CV_8U SurfaceClass
  cv::Mat step_mask;    // CV_8U 1-based step id, 0 = not a step surface
  std::vector<GroundTruthLine> lines;
};

// Renders frames; keeps every buffer, so after the first frame of a size nothing large is
// allocated again.
class FrameGenerator {
 public:
  // noise_k is taken from each scene's appearance.
  DepthSensorSettings depth_settings;
  LineVisibilitySettings line_settings;
  // Off: bgr is the noise-free shading and depth_mm the exact depth in mm (for tests).
  bool sensor_effects = true;

  // A random scene from `seed` (sampleScene), seen from its sampled camera.
  void generate(std::uint64_t seed, const PinholeIntrinsics& intrinsics, SyntheticFrame& frame,
                const SceneRanges& ranges = {});
  // The scene of `parameters` seen from its own camera placement.
  void generate(const SceneParameters& parameters, std::uint64_t noise_seed, SyntheticFrame& frame);
  // The scene of `parameters` from the given camera pose; noise_seed seeds the sensor noise.
  // world_from_stair places the stair in the world frame.
  void render(const SceneParameters& parameters, const Eigen::Isometry3d& stair_from_camera,
              const Eigen::Isometry3d& world_from_stair, std::uint64_t noise_seed,
              SyntheticFrame& frame);

  const Scene& scene() const { return scene_; }
  const cv::Mat& faceIndex() const { return face_index_; }

 private:
  Scene scene_;
  Rasterizer rasterizer_;
  Shader shader_;
  DepthSensor depth_sensor_;
  ColorSensor color_sensor_;
  cv::Mat face_index_;
};

}  // namespace synth
}  // namespace stairnet
