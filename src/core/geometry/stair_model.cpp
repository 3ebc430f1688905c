#include "stairnet/geometry/stair_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "stair_model/climbing_axis.hpp"
#include "stair_model/flight_chain.hpp"
#include "stair_model/flight_measurement.hpp"
#include "stair_model/nosing_lines.hpp"
#include "stair_model/observation_points.hpp"
#include "stair_model/robot_floor_check.hpp"
#include "stair_model/segmentation_pass.hpp"
#include "stair_model/step_pairing.hpp"
#include "stair_model/surface_measurement.hpp"
#include "stair_model/types.hpp"
#include "stairnet/geometry/stair_plausibility.hpp"
#include "stairnet/stopwatch.hpp"

namespace stairnet {
namespace {

// The extension places a step on as many pixels as the segmentation needs for a surface, less
// those its count leaves out (StairModelParams::extension_support_share).
FlightExtensionParams extensionParams(const StairModelParams& params) {
  FlightExtensionParams extension;
  extension.min_surface_pixels =
      static_cast<int>(std::lround(params.extension_support_share * params.min_surface_pixels));
  return extension;
}

}  // namespace

// Everything the passes keep between frames (no reallocation once warm).
struct StairModelEstimator::State {
  explicit State(const StairModelParams& params)
      : measurer(params.plane_fit), extender(extensionParams(params)), relabeler(params.relabel) {}

  stair_passes::FrameGeometry frame;
  stair_passes::SurfaceLayer treads;
  stair_passes::SurfaceLayer risers;
  std::vector<ImageLine> split_lines;  // the frame's convex lines in depth-image pixels
  stair_passes::ClimbingAxisFinder axis_finder;
  stair_passes::SurfaceMeasurer measurer;
  stair_passes::MeasuredSurfaces surfaces;
  std::vector<stair_passes::StepBuild> steps;
  FlightExtender extender;
  OrientationRelabeler relabeler;
};

StairModelEstimator::StairModelEstimator(StairModelParams params)
    : params_(params), state_(std::make_unique<State>(params_)) {}

StairModelEstimator::~StairModelEstimator() = default;

StairModelEstimator::StairModelEstimator(const StairModelEstimator& other)
    : params_(other.params_),
      debug_(other.debug_),
      state_(std::make_unique<State>(*other.state_)) {}

StairModelEstimator& StairModelEstimator::operator=(const StairModelEstimator& other) {
  if (this != &other) {
    params_ = other.params_;
    debug_ = other.debug_;
    state_ = std::make_unique<State>(*other.state_);
  }
  return *this;
}

StairModelEstimator::StairModelEstimator(StairModelEstimator&& other) noexcept = default;
StairModelEstimator& StairModelEstimator::operator=(StairModelEstimator&& other) noexcept = default;

void StairModelEstimator::setParams(const StairModelParams& params) {
  params_ = params;
  state_->measurer.setPlaneFit(params.plane_fit);
  state_->extender.setParams(extensionParams(params));
  state_->relabeler.setParams(params.relabel);
}

const SurfacePoints& StairModelEstimator::points(SurfaceClass surface) const {
  return surface == kTread ? state_->treads.points : state_->risers.points;
}

const SurfaceSegmenter& StairModelEstimator::segmenter(SurfaceClass surface) const {
  return surface == kTread ? state_->treads.segmenter : state_->risers.segmenter;
}

void StairModelEstimator::estimate(const StairObservation& observation, StairEstimate& estimate) {
  if (observation.clouds == nullptr) {
    throw std::invalid_argument("StairModelEstimator: observation has no clouds");
  }
  if (!observation.intrinsics.valid()) {
    throw std::invalid_argument("StairModelEstimator: invalid depth intrinsics (fx " +
                                std::to_string(observation.intrinsics.fx) + ", size " +
                                std::to_string(observation.intrinsics.width) + "x" +
                                std::to_string(observation.intrinsics.height) + ")");
  }
  if (!(observation.gravity.norm() > 1e-9) || !observation.gravity.allFinite()) {
    throw std::invalid_argument("StairModelEstimator: gravity vector is zero or not finite");
  }
  estimate.clear();
  debug_.treads.clear();
  debug_.risers.clear();
  debug_.surfaces.clear();
  debug_.implausibility = Implausibility::kNone;
  run(observation, estimate);
}

// Pass 1: the clouds as target-frame points (relabelled by depth where it contradicts the
// network), and the frame's split lines for pass 2.
void StairModelEstimator::loadObservation(const StairObservation& observation) {
  State& s = *state_;
  const SurfaceClouds& clouds = *observation.clouds;
  s.frame.stride =
      params_.pixel_stride > 0 ? params_.pixel_stride : stair_passes::detectStride(clouds);
  s.frame.image_size = observation.intrinsics.size();
  s.frame.camera_centre = observation.target_from_camera.translation();
  s.frame.up = -observation.gravity.normalized();
  stair_passes::loadPoints(clouds.tread, clouds.tread_pixels, observation.intrinsics,
                           observation.target_from_camera, "tread", s.treads.points);
  stair_passes::loadPoints(clouds.riser, clouds.riser_pixels, observation.intrinsics,
                           observation.target_from_camera, "riser", s.risers.points);
  if (params_.relabel_by_depth && observation.depth != nullptr && observation.gravity_aligned) {
    s.relabeler.relabel(*observation.depth, observation.intrinsics, observation.target_from_camera,
                        s.frame.up, s.treads.points, s.risers.points);
  }
  stair_passes::convexSplitLines(params_, observation, s.split_lines);
}

void StairModelEstimator::run(const StairObservation& observation, StairEstimate& estimate) {
  Stopwatch watch;
  State& s = *state_;
  loadObservation(observation);
  stair_passes::segmentSurfaces(params_, observation.gravity_aligned, s.split_lines, s.frame,
                                s.treads, s.risers, debug_.treads, debug_.risers);
  debug_.up = s.frame.up;
  debug_.stride = s.frame.stride;
  debug_.segment_ms = watch.lap();
  estimate.gravity_aligned = observation.gravity_aligned;
  if (!debug_.treads.empty() || !debug_.risers.empty()) buildModel(observation, estimate);
  debug_.model_ms = watch.lap();
}

// Passes 3-9: the climbing axis, the measured surfaces, the steps, the flight and its
// measurement, then the flight's extension along the depth.
void StairModelEstimator::buildModel(const StairObservation& observation, StairEstimate& estimate) {
  State& s = *state_;
  const stair_passes::ClimbingAxis climb = s.axis_finder.find(
      params_, s.frame, observation.target_from_camera, s.treads, debug_.treads, debug_.risers);
  const stair_passes::Axes& axes = climb.axes;
  s.measurer.measure(params_, s.frame, observation.intrinsics, axes, s.treads, debug_.treads,
                     kTread, s.surfaces.treads);
  s.measurer.measure(params_, s.frame, observation.intrinsics, axes, s.risers, debug_.risers,
                     kRiser, s.surfaces.risers);
  stair_passes::dropImplausibleSurfaces(s.frame, axes, s.surfaces);
  stair_passes::summarise(s.surfaces, debug_.surfaces);
  stair_passes::pairSteps(params_, observation, axes, s.surfaces, s.steps);
  stair_passes::refineNosingsWithLines(params_, observation, s.frame, axes, s.surfaces, s.steps);
  const double camera_x = axes.toFrame(s.frame.camera_centre).x();
  const std::vector<stair_passes::StepBuild> flight =
      stair_passes::chainFlight(params_, s.steps, s.surfaces, camera_x);
  if (flight.empty()) return;
  stair_passes::measureFlight(params_, axes, climb.sign, camera_x, s.surfaces, flight,
                              observation.gravity_aligned, estimate);
  if (params_.extend_flight && estimate.detected) {
    FlightExtensionInput input;
    input.intrinsics = observation.intrinsics;
    input.target_from_camera = observation.target_from_camera;
    input.depth = observation.depth;
    s.extender.extend(input, estimate);
  }
  debug_.implausibility = findImplausibility(estimate, params_, observation.risers_labelled);
  if (debug_.implausibility == Implausibility::kNone) {
    // The depth where the flight meets the robot's floor (robot_floor_check.hpp).
    if (stair_passes::firstTreadAboveFloor(observation, estimate)) {
      debug_.implausibility = Implausibility::kFirstTreadAboveFloor;
    } else if (stair_passes::landingDropsTowardsRobot(observation, estimate)) {
      debug_.implausibility = Implausibility::kLandingDropsTowardsRobot;
    }
  }
  if (debug_.implausibility != Implausibility::kNone) {
    estimate.clear();
    estimate.gravity_aligned = observation.gravity_aligned;
  }
}

}  // namespace stairnet
