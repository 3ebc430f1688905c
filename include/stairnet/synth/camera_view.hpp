#pragma once

#include <Eigen/Geometry>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/synth/scene_parameters.hpp"

namespace stairnet {
namespace synth {

// A pinhole camera placed in the stair frame. Camera coordinates are the optical frame
// (x right, y down, z forward); pixel (u, v) is an integer index and its ray is
// K^-1 [u v 1]^T, as in PinholeIntrinsics.
struct CameraView {
  PinholeIntrinsics intrinsics;
  Eigen::Isometry3d stair_from_camera = Eigen::Isometry3d::Identity();

  Eigen::Vector3d ray(double u, double v) const {
    return {(u - intrinsics.cx) / intrinsics.fx, (v - intrinsics.cy) / intrinsics.fy, 1.0};
  }
  // Pixel-index coordinates of a point in camera coordinates (z > 0).
  Eigen::Vector2d project(const Eigen::Vector3d& point_camera) const {
    return {intrinsics.fx * point_camera.x() / point_camera.z() + intrinsics.cx,
            intrinsics.fy * point_camera.y() / point_camera.z() + intrinsics.cy};
  }
};

// camera_link (x forward, y left, z up) -> optical frame (x right, y down, z forward).
Eigen::Isometry3d linkFromOptical();
// Pose of the camera's optical frame relative to the base (the floor point under the camera,
// x = heading, z up): `height` up, then pitch (positive up) and roll.
Eigen::Isometry3d baseFromCamera(const CameraPlacement& placement);
// Pose of the base in the stair frame: `distance` before the first nosing the camera meets
// (step 1 ascending, the top step descending), `lateral` to the side, heading along the
// walking direction plus yaw.
Eigen::Isometry3d stairFromBase(const SceneParameters& parameters);
// Both together, as a CameraView with the parameters' intrinsics.
CameraView cameraViewOf(const SceneParameters& parameters);

}  // namespace synth
}  // namespace stairnet
