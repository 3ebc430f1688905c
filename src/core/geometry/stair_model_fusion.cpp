#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/geometry/fused_stair_choice.hpp"
#include "stairnet/geometry/nosing_view.hpp"
#include "stairnet/geometry/robust_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace stairnet {
namespace {

constexpr double kDepthTreadTiltDeg = 4.0;
constexpr int kMinLevelBandSteps = 3;
// The depth's flights leave the extension the lowest treads of a descent and the far risers of
// an ascent, where its pixel count falls short of the surfaces' (extension_support_share).
constexpr double kDepthExtensionSupportShare = 0.8;

// The depth labels are the depth's own classes: the relabeler has nothing to correct there.
StairModelParams depthEstimatorParams(StairModelParams params) {
  params.relabel_by_depth = false;
  params.pixel_stride = 0;
  // The classifier's treads are level within about 25 degrees, so a ramp's surface passes it;
  // cut by height into fragments it would make a flight. A tread fitted freely to the depth is
  // level within a degree or two.
  params.max_tread_tilt_deg = std::min(params.max_tread_tilt_deg, kDepthTreadTiltDeg);
  params.extension_support_share =
      std::min(params.extension_support_share, kDepthExtensionSupportShare);
  return params;
}

// Fused, the network's treads must be level in the depth too: a ramp or a sloping seat the
// network calls tread is tilted by more than the depth's tread limit.
StairModelParams networkEstimatorParams(StairModelParams params) {
  if (params.surface_source == SurfaceSource::kFused) {
    params.max_tread_tilt_deg = std::min(params.max_tread_tilt_deg, kDepthTreadTiltDeg);
  }
  return params;
}

// Levels on the depth clouds' grid, as large as a surface must be.
LevelBandParams levelBandParams(const StairModelParams& params) {
  LevelBandParams levels;
  levels.stride = std::max(params.depth_cloud_stride, 1);
  levels.min_pixels = params.min_surface_pixels;
  return levels;
}

CloudParams depthCloudParams(const StairModelParams& params) {
  CloudParams cloud;
  cloud.stride = std::max(params.depth_cloud_stride, 1);
  cloud.with_color = false;
  return cloud;
}

// Every measured value within 25 % (at least 3 cm) of the values' median and inside [low, high].
bool consistent(const std::vector<double>& values, double low, double high) {
  std::vector<double> scratch = values;
  const double centre = upperMedian(scratch);
  if (!std::isfinite(centre)) return true;
  const double tolerance = std::max(0.03, 0.25 * centre);
  return std::all_of(values.begin(), values.end(), [&](double value) {
    return value >= low && value <= high && std::abs(value - centre) <= tolerance;
  });
}

}  // namespace

bool depthStairIsPlausible(const StairEstimate& estimate, const StairModelParams& params) {
  if (!estimate.detected || estimate.step_count < 1) return false;
  if (estimate.step_count == 1) {
    const StairStepEstimate& step = estimate.steps.front();
    return step.has_riser && step.has_tread && std::isfinite(step.rise) &&
           step.rise >= params.min_rise && step.rise <= params.max_rise;
  }
  std::vector<double> rises, runs;
  for (const StairStepEstimate& step : estimate.steps) {
    if (std::isfinite(step.rise)) rises.push_back(step.rise);
    if (std::isfinite(step.run)) runs.push_back(step.run);
  }
  // Two steps are two treads at different heights or two nosings a run apart: at least one
  // rise and one run measured.
  if (rises.empty() || runs.empty()) return false;
  return consistent(rises, params.min_rise, params.max_rise) &&
         consistent(runs, params.min_run, params.max_run);
}

StairModelFusion::StairModelFusion(StairModelParams params)
    : params_(params),
      network_estimator_(networkEstimatorParams(params)),
      depth_estimator_(depthEstimatorParams(params)),
      classifier_(params.depth_surfaces),
      level_bands_(levelBandParams(params)),
      depth_cloud_builder_(depthCloudParams(params)) {}

void StairModelFusion::setParams(const StairModelParams& params) {
  params_ = params;
  network_estimator_.setParams(networkEstimatorParams(params));
  depth_estimator_.setParams(depthEstimatorParams(params));
  classifier_.setParams(params.depth_surfaces);
  level_bands_ = LevelBandLabeler(levelBandParams(params));
  depth_cloud_builder_.setParams(depthCloudParams(params));
}

bool StairModelFusion::estimateFromDepth(const StairObservation& observation) {
  depth_estimate_.clear();
  if (!observation.depth || observation.depth->empty()) {
    depth_problem_ = "no depth image";
    depth_labels_.release();
    return false;
  }
  const Eigen::Vector3d up_camera =
      observation.gravity_aligned
          ? Eigen::Vector3d(observation.target_from_camera.linear().transpose() *
                            -observation.gravity)
          : Eigen::Vector3d::Zero();
  if (!classifier_.classify(*observation.depth, observation.intrinsics, up_camera, depth_labels_)) {
    depth_problem_ = classifier_.failureReason();
    return false;
  }
  // The points of the depth the labels were given on: speckled surfaces filled.
  depth_cloud_builder_.build(depth_labels_, classifier_.labelledDepth(), observation.intrinsics,
                             cv::Mat(), ColorOrder::kBGR, depth_clouds_);
  StairObservation from_depth = observation;
  from_depth.clouds = &depth_clouds_;
  from_depth.risers_labelled = !depth_clouds_.riser.empty();
  if (params_.surface_source == SurfaceSource::kDepth) from_depth.lines = nullptr;
  depth_estimator_.estimate(from_depth, depth_estimate_);
  if (!depthStairIsPlausible(depth_estimate_, params_) && !depth_clouds_.riser.empty()) {
    // From the depth alone a piece of a side wall is as vertical as a riser, and the estimator
    // takes the flight's climbing axis from its risers: a descending flight seen from above
    // shows no riser of its own. Without the riser-like surfaces the treads' edges give the
    // axis.
    depth_clouds_.riser.clear();
    depth_clouds_.riser_pixels.clear();
    from_depth.risers_labelled = false;
    depth_estimator_.estimate(from_depth, depth_estimate_);
  }
  const bool plausible = depthStairIsPlausible(depth_estimate_, params_);
  const bool descending = plausible && depth_estimate_.direction == StairDirection::kDescending;
  if ((!plausible || descending) && level_bands_.label(*observation.depth, observation.intrinsics,
                                                       up_camera, depth_labels_) > 0) {
    // Looking down a flight, the treads below the landing show as bands too thin for the
    // classifier; their heights still stand out. Tread-like surfaces only, as above.
    depth_cloud_builder_.build(depth_labels_, *observation.depth, observation.intrinsics, cv::Mat(),
                               ColorOrder::kBGR, depth_clouds_);
    depth_clouds_.riser.clear();
    depth_clouds_.riser_pixels.clear();
    from_depth.risers_labelled = false;
    depth_estimator_.estimate(from_depth, level_band_estimate_);
    // Two levels are as often a seat above a floor: thin bands must make three steps.
    const bool found = level_band_estimate_.step_count >= kMinLevelBandSteps &&
                       depthStairIsPlausible(level_band_estimate_, params_);
    if (found && (!plausible || (level_band_estimate_.direction == StairDirection::kDescending &&
                                 level_band_estimate_.step_count > depth_estimate_.step_count))) {
      std::swap(depth_estimate_, level_band_estimate_);
    }
  }
  if (!depthStairIsPlausible(depth_estimate_, params_)) {
    depth_estimate_.clearKeepingGravity();
  }
  return true;
}

void StairModelFusion::estimate(const StairObservation& observation, StairEstimate& estimate) {
  depth_problem_.clear();
  drop_off_ = DropOff();
  const SurfaceSource source = params_.surface_source;
  network_estimate_.clear();
  if (source != SurfaceSource::kDepth) {
    network_estimator_.estimate(observation, network_estimate_);
    for (StairStepEstimate& step : network_estimate_.steps) step.source = EvidenceSource::kNetwork;
    if (network_estimate_.detected) network_estimate_.source = EvidenceSource::kNetwork;
  }
  if (source == SurfaceSource::kNetwork) {
    depth_labels_.release();
    depth_estimate_.clear();
    estimate = network_estimate_;
    // The drop-off needs the depth alone: a landing's edge shows no step to the network.
    if (observation.depth && !observation.depth->empty()) findDropOff(observation, estimate);
    return;
  }
  StairObservation depth_observation = observation;
  if (!depth_observation.clouds) depth_observation.clouds = &no_clouds_;
  const bool have_depth = estimateFromDepth(depth_observation);
  if (source == SurfaceSource::kDepth) {
    estimate = depth_estimate_;
    if (estimate.detected) markEvidence(StairEstimate(), EvidenceSource::kDepth, estimate);
    if (!have_depth) estimate.source = EvidenceSource::kNone;
    if (have_depth) findDropOff(observation, estimate);
    return;
  }

  // Fused: far steps whose nosing cannot be in view are no visible steps of either flight; then
  // the network's stair unless the depth's is the better one (fuseStairEstimates).
  fused_network_ = network_estimate_;
  fused_depth_ = depth_estimate_;
  dropFarStepsWithNosingOutOfView(observation.intrinsics, observation.target_from_camera,
                                  fused_network_);
  dropFarStepsWithNosingOutOfView(observation.intrinsics, observation.target_from_camera,
                                  fused_depth_);
  fuseStairEstimates(fused_network_, fused_depth_, have_depth, params_, estimate);
  if (have_depth) findDropOff(observation, estimate);
}

void StairModelFusion::findDropOff(const StairObservation& observation, StairEstimate& estimate) {
  const bool steps = estimate.detected && estimate.step_count > 0;
  if (steps && estimate.step_count > kMaxUnconfirmedFusedSteps) return;
  if (!observation.gravity_aligned) return;  // a level floor needs the true up
  const Eigen::Vector3d up = -observation.gravity.normalized();
  if (!drop_off_detector_.detect(*observation.depth, observation.intrinsics,
                                 observation.target_from_camera, up, drop_off_)) {
    return;
  }
  // A short stair stands unless the floor runs on level past all its steps.
  if (steps && !stairLiesBeforeDropOff(estimate, drop_off_, observation.target_from_camera)) {
    drop_off_ = DropOff();
    return;
  }
  estimate.gravity_aligned = observation.gravity_aligned;
  fillDropOffEstimate(drop_off_, up, estimate);
}

}  // namespace stairnet
