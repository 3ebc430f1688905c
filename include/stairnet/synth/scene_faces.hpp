#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "stairnet/synth/scene.hpp"

namespace stairnet {
namespace synth {

// The scene builder's primitives, stair frame.

// The rectangle corner, corner + a, corner + a + b, corner + b; its normal is a x b (the side
// it is seen from). Degenerate rectangles are skipped.
void addRectangle(std::vector<Face>& faces, const Eigen::Vector3d& corner, const Eigen::Vector3d& a,
                  const Eigen::Vector3d& b, SurfaceClass surface, int step, MaterialSlot material);

// A background box of any orientation, all six faces: `size` along its own axes, turned by yaw
// about z, then pitched about its own y axis (positive pitch tilts its +x end down).
void addOrientedBox(std::vector<Face>& faces, const Eigen::Vector3d& center,
                    const Eigen::Vector3d& size, double yaw_deg, double pitch_deg,
                    MaterialSlot material);

}  // namespace synth
}  // namespace stairnet
