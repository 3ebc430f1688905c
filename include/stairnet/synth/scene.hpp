#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "stairnet/class_mask.hpp"
#include "stairnet/synth/scene_parameters.hpp"
#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace synth {

enum MaterialSlot : std::uint8_t {
  kStairMaterial = 0,
  kFloorMaterial,
  kWallMaterial,
  kDoorMaterial,
  kBoxMaterial,
  kPersonMaterial,
  kShoeMaterial,
  kRailMaterial,
  kTrimMaterial,
  kCeilingMaterial,
  kMaterialSlotCount
};

// One planar rectangle of the scene (every surface here is a box face), stair frame.
struct Face {
  // Counter-clockwise seen from the front, i.e. from the side `normal` points to.
  std::array<Eigen::Vector3d, 4> corners;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;  // normal . p = offset
  // Texture coordinates are p . u_axis and p . v_axis (metres), continuous across faces.
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();
  SurfaceClass surface = kBackground;
  std::uint8_t step = 0;  // 1-based step of a riser or tread, 0 otherwise
  std::uint8_t material = kFloorMaterial;
  // Where t (p . v_axis) lies in [trim_begin, trim_end) the face shows the trim material
  // (nosing strips, edge trims); empty by default.
  float trim_begin = 0.0f, trim_end = 0.0f;
};

struct Scene {
  std::vector<Face> faces;
  std::array<MaterialSpec, kMaterialSlotCount> materials;
  StairGeometry geometry;
};

// Builds the room, the flight and the distractors of `parameters` (reusing scene's vectors).
// world_from_stair places the stair in the world (odom) frame for the ground truth.
void buildScene(const SceneParameters& parameters, const Eigen::Isometry3d& world_from_stair,
                Scene& scene);

}  // namespace synth
}  // namespace stairnet
