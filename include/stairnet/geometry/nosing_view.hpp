#pragma once

#include <Eigen/Geometry>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

// Whether any of the segment's samples (target frame) projects into the image, at least
// margin_px inside its border.
bool segmentInView(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& target_from_camera,
                   const Eigen::Vector3d& start, const Eigen::Vector3d& end, double margin_px);

// Removes the far steps of an ascending flight that only a piece of their riser shows: no tread
// seen, and the nosing, one typical rise above the step below, out of the image. Near the top
// of the view the border cuts such a riser below its top edge, where a speck-filled depth makes
// the cut look like the riser's own edge; the step's nosing is not in view. Returns how many were
// removed (step_count and the riser point count follow).
int dropFarStepsWithNosingOutOfView(const PinholeIntrinsics& intrinsics,
                                    const Eigen::Isometry3d& target_from_camera,
                                    StairEstimate& estimate);

}  // namespace stairnet
