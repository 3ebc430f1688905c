#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "stairnet/geometry/depth_surface_classifier.hpp"
#include "stairnet/geometry/drop_off.hpp"
#include "stairnet/geometry/level_band_labels.hpp"
#include "stairnet/geometry/stair_model.hpp"
#include "stairnet/surface_cloud.hpp"

namespace stairnet {

// The 3D stair model from the surfaces StairModelParams::surface_source names:
// - network: the observation's clouds (the network's masks), as StairModelEstimator;
// - depth: the depth surface classifier's tread/riser labels over the whole depth image; a stair
//   needs two or more steps whose rises and runs agree, or one step with its riser and its tread
//   (a curb);
// - fused: both. The depth's stair replaces the network's where the network has none, climbs
//   the other way, or has fewer steps; otherwise the network's stands. A step of the chosen
//   stair that the other source found too (its nosing within a sixth of a step) is kBoth.
//   The network's stair lines refine the nosings of either.
// With any source, depth, known gravity and no step found, the floor ending at a drop in the
// depth is a drop-off (StairEstimate::drop_off, DropOffDetector): a descending flight whose
// steps are out of view.
// One per thread; buffers are kept between frames.
class StairModelFusion {
 public:
  explicit StairModelFusion(StairModelParams params = {});

  const StairModelParams& params() const { return params_; }
  void setParams(const StairModelParams& params);

  // As StairModelEstimator::estimate (throws the same errors on bad network clouds; without
  // network clouds in depth mode an empty cloud set stands in for them).
  void estimate(const StairObservation& observation, StairEstimate& estimate);

  // Why the last frame had no depth surfaces (no valid depth, unknown gravity, no depth image);
  // empty when the depth was used or not asked for. For diagnostics.
  const std::string& depthProblem() const { return depth_problem_; }
  // The last frame's depth labels (CV_8UC1 SurfaceClass at the depth's size; empty when none).
  const cv::Mat& depthLabels() const { return depth_labels_; }
  // The network's and the depth's own estimates of the last frame (those that ran).
  const StairEstimate& networkEstimate() const { return network_estimate_; }
  const StairEstimate& depthEstimate() const { return depth_estimate_; }
  const StairModelEstimator& networkEstimator() const { return network_estimator_; }
  const DropOff& dropOff() const { return drop_off_; }

 private:
  // Labels, clouds and the depth-only estimate; false (depth_problem_ set) without them.
  bool estimateFromDepth(const StairObservation& observation);
  // Without steps: a drop-off where the depth shows the floor ending at a drop.
  void findDropOff(const StairObservation& observation, StairEstimate& estimate);

  StairModelParams params_;
  StairModelEstimator network_estimator_;
  StairModelEstimator depth_estimator_;
  DepthSurfaceClassifier classifier_;
  LevelBandLabeler level_bands_;
  DropOffDetector drop_off_detector_;
  DropOff drop_off_;
  SurfaceCloudBuilder depth_cloud_builder_;
  cv::Mat depth_labels_;
  SurfaceClouds depth_clouds_;
  SurfaceClouds no_clouds_;
  StairEstimate network_estimate_;
  StairEstimate depth_estimate_;
  StairEstimate level_band_estimate_;  // the depth's third pass, on the level bands
  // The two estimates as the fused choice sees them (far steps out of view removed).
  StairEstimate fused_network_;
  StairEstimate fused_depth_;
  std::string depth_problem_;
};

// The evidence rule of a stair found in the depth alone: at least two steps whose rises and
// runs (where measured) lie within 25 % (at least 3 cm) of their medians and inside the
// params' limits, or a single step with its riser and its tread seen and a plausible rise.
bool depthStairIsPlausible(const StairEstimate& estimate, const StairModelParams& params);

}  // namespace stairnet
