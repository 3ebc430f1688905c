#include "stairnet/synth/camera_view.hpp"

#include <cmath>

#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace synth {

namespace {
double radians(double degrees) { return degrees * M_PI / 180.0; }
}  // namespace

Eigen::Isometry3d linkFromOptical() {
  Eigen::Matrix3d rotation;
  // Columns: the optical axes expressed in camera_link.
  rotation << 0, 0, 1,  //
      -1, 0, 0,         //
      0, -1, 0;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation;
  return transform;
}

Eigen::Isometry3d baseFromCamera(const CameraPlacement& placement) {
  Eigen::Isometry3d link = Eigen::Isometry3d::Identity();
  link.translation() = Eigen::Vector3d(0, 0, placement.height);
  // Rotation about +y turns +x towards -z, so looking up (positive pitch) is a negative angle.
  link.linear() = (Eigen::AngleAxisd(-radians(placement.pitch_deg), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(radians(placement.roll_deg), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  return link * linkFromOptical();
}

Eigen::Isometry3d stairFromBase(const SceneParameters& parameters) {
  const StairLayout layout(parameters.stair);
  const CameraPlacement& camera = parameters.camera;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  double heading = radians(camera.yaw_deg);
  if (parameters.direction == StairDirection::kAscending) {
    base.translation() = Eigen::Vector3d(-camera.distance, camera.lateral, layout.floorHeight());
  } else {
    const int top = parameters.stair.step_count;
    base.translation() = Eigen::Vector3d(layout.nosingX(top) + camera.distance, camera.lateral,
                                         layout.treadHeight(top));
    heading += M_PI;
  }
  base.linear() = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return base;
}

CameraView cameraViewOf(const SceneParameters& parameters) {
  CameraView view;
  view.intrinsics = parameters.intrinsics;
  view.stair_from_camera = stairFromBase(parameters) * baseFromCamera(parameters.camera);
  return view;
}

}  // namespace synth
}  // namespace stairnet
