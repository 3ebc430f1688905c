#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "stairnet/geometry/kalman_filter.hpp"
#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

struct StairTrackerParams;  // stair_tracker.hpp

// One step of a track's lattice.
struct StepTrack {
  ScalarKalman rise, run, width;
  int hits = 0;
  int riser_hits = 0;  // detections that saw the riser below its nosing
};
// One tracked stair in the fixed frame: the stair frame's pose (origin = the nosing centre of
// its lattice step 0, yaw of the climbing direction), the mean rise / run / width, and per
// lattice step its own rise, run and width, each in a random-walk Kalman filter.
struct StairTrack {
  std::uint32_t id = 0;
  int hits = 0;
  double created = 0.0;
  double last_update = 0.0;
  double last_predict = 0.0;
  double confidence = 0.0;  // running mean of the associated detections' confidence
  int ascending_votes = 0;
  int descending_votes = 0;
  int position_rejections = 0;  // outlying step-0 positions in a row
  // The track this one started on top of (same place and climbing direction, lattice not
  // matching): it takes over that id once confirmed and once the other is no longer seen.
  std::uint32_t supersedes = 0;
  bool shape_settled = false;  // shape taken over from the stair it started on
  PlanarKalman xy;             // lattice step 0's nosing centre, horizontally
  ScalarKalman z, yaw;         // its height; the climbing direction's yaw
  ScalarKalman rise, run, width;
  std::map<int, StepTrack> steps;  // by lattice index
};
// Lattice fit of a detection to a track: per detected step its lattice index, and how well
// the fit holds (worst residual as fractions of run and rise).
struct LatticeFit {
  bool valid = false;
  std::vector<int> lattice;
  double run_residual = 0.0;
  double rise_residual = 0.0;
};

// Yaw of an estimate's climbing direction about the fixed frame's z (radians).
double climbYaw(const StairEstimate& estimate);
// The angle in [-pi, pi].
double wrapAngle(double angle);

// Ages every filter of the track to `time` (random walk since its last prediction).
void predictTrack(const StairTrackerParams& params, double time, StairTrack& track);

// Fuses a detection (fixed frame) whose steps lie on the track's lattice as `fit` says: the
// shape (yaw, rise, run, width), lattice step 0's position and each step's own rise, run and
// width. Settled tracks gate outlying measurements (StairTrackerParams::outlier_gate_sigmas).
// The first detection only initialises the track's filters it has not set.
void fuseDetection(const StairTrackerParams& params, const StairEstimate& detection,
                   const LatticeFit& fit, double time, StairTrack& track);

// The track as a stair estimate (fixed frame): the lattice's steps seen in min_hits detections
// in walking order, without a floor "step" at its bottom; false when no step remains.
bool reportTrack(const StairTrackerParams& params, const StairTrack& track,
                 const Eigen::Vector3d& robot_position, StairEstimate& out);

}  // namespace stairnet
