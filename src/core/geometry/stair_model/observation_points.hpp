#pragma once

// Pass 1 of the stair model: the observation's clouds as target-frame points.

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/surface_segmentation.hpp"
#include "stairnet/surface_cloud.hpp"

namespace stairnet {
namespace stair_passes {

// Smallest positive column step between consecutive points of one row: the cloud's stride.
int detectStride(const SurfaceClouds& clouds);

// One class's cloud into `out` (target frame, with its pixels), dropping non-finite points and
// pixels outside the image. Throws std::invalid_argument naming `name` when the cloud and its
// pixels differ in size.
void loadPoints(const SurfaceCloud& cloud, const std::vector<cv::Point>& pixels,
                const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& target_from_camera,
                const char* name, SurfacePoints& out);

}  // namespace stair_passes
}  // namespace stairnet
