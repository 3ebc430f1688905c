#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/synth/legged_trajectory.hpp"
#include "stairnet/synth/scene_parameters.hpp"

namespace stairnet {
namespace synth {

enum class DirectionChoice { kRandom, kAscending, kDescending };

struct SequenceOptions {
  std::string out_dir;
  int frames = 90;
  double rate = 15.0;  // frames per second
  std::uint64_t seed = 0;
  cv::Size size{640, 480};
  double imu_rate = 200.0;
  bool imu_noise = true;  // small white noise on the IMU (accel 0.02 m/s^2, gyro 0.002 rad/s)
  DirectionChoice direction = DirectionChoice::kRandom;
};

// The sensor rig on the robot: base_link -> camera_link, and from camera_link the colour
// optical frame and the IMU (camera_imu_optical_frame, optical orientation).
struct CameraRig {
  Eigen::Isometry3d base_from_link = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d link_from_color = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d link_from_imu = Eigen::Isometry3d::Identity();
};

// Everything a sequence is made of, drawn from the seed: scene, gait, rig.
struct SequencePlan {
  SceneParameters scene;
  GaitParameters gait;
  CameraRig rig;
};
SequencePlan planSequence(const SequenceOptions& options);

// Renders a walk towards and onto (or down) the stairs:
//   rgb/NNNNNN.png (colour), depth/NNNNNN.png (16-bit mm, aligned to colour),
//   gt_masks/NNNNNN.png, gt_depth/NNNNNN.png, ground_truth/NNNNNN.json per frame, and
//   sequence.json: intrinsics, rate, frame stamps, odom -> base_link per frame, the static
//   transforms, IMU samples, the stair geometry.
void writeSequence(const SequenceOptions& options, const std::function<void(int)>& progress = {});

}  // namespace synth
}  // namespace stairnet
