#pragma once

// stairnet_stair_eval's ground truth of one frame, and the --only N dump of one scene.

#include <vector>

#include <Eigen/Geometry>

#include "stairnet/geometry/stair_model.hpp"
#include "stairnet/pipeline.hpp"
#include "stairnet/surface_cloud.hpp"
#include "stairnet/synth/frame_generator.hpp"

namespace stairnet {

// Ground truth of one frame that the errors are measured against.
struct Truth {
  std::vector<int> visible;  // the visible steps' numbers (1 = lowest)
  // Per step number (index 0 unused): the distance from the camera to its nosing segment.
  std::vector<double> nosing_distance;
  int near_steps = 0;  // visible steps within eval::kNearRange
  Eigen::Isometry3d stair_from_world = Eigen::Isometry3d::Identity();
};

// Every step of one scene, estimated (in the stair frame of the ground truth) and true; the
// fragments' surfaces and overlays in /tmp.
void dumpScene(const synth::SyntheticFrame& frame, const Truth& truth, const StairEstimate& e,
               const StairModelEstimator& estimator);

// The network's masks and lines over the image, the depth and the filtered cloud points (right
// class blue / red, wrong white / green) as /tmp/stair_eval_{network,depth,filtered}.png.
void dumpNetworkViews(const synth::SyntheticFrame& frame, const Detection& detection,
                      const SurfaceClouds& filtered_clouds);

}  // namespace stairnet
