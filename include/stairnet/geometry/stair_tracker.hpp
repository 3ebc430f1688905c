#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/geometry/stair_track.hpp"

namespace stairnet {

struct StairTrackerParams {
  // A track is forgotten when no detection was associated with it for this long (seconds).
  double timeout_s = 2.0;
  // Tracks are reported once they have this many associated detections.
  int min_hits = 2;
  // Of the reported tracks updated within this many seconds of the newest update, the one with
  // the most detections is published: a young duplicate must not take over with every update.
  double recent_s = 0.5;
  // Association gates: climbing directions within this angle (about the fixed frame's z), the
  // detection's nosings on the track's step lattice within these fractions of a run / rise, and
  // sideways within the track's width plus this margin (metres).
  double max_yaw_difference_deg = 20.0;
  double max_lattice_run_fraction = 0.35;
  double max_lattice_rise_fraction = 0.35;
  double lateral_margin = 0.3;
  // Random-walk process noise (one-sigma drift per sqrt(second)) of the stair pose and of the
  // step parameters; small, since a stair does not move in the fixed frame.
  double position_drift = 0.01;
  double yaw_drift_deg = 0.5;
  double parameter_drift = 0.001;
  // Measurement noise floors: a frame's reported uncertainties are optimistic about systematic
  // errors (calibration, mask edges), metres / degrees.
  double min_position_stddev = 0.01;
  double min_parameter_stddev = 0.004;
  double yaw_stddev_deg = 2.0;
  // Measurements farther than this many standard deviations from a settled track (>= min_hits)
  // are dropped as outliers (the track still counts as seen).
  double outlier_gate_sigmas = 4.0;
  int max_rejections = 3;
};

// Tracks stairs over frames in a fixed frame (odom) whose -z is gravity. Each track holds the
// stair frame's pose (origin = the nosing centre of its lattice step 0, yaw of the climbing
// direction), the mean rise / run / width and, per step of its lattice, the step's own rise,
// run and width, each in a random-walk Kalman filter. Detections are associated with the track
// whose step lattice their nosings fit (so a detection whose first visible step is another one
// still lands on the right steps); unmatched detections start new tracks with a new id. A new
// track on the same stair as an existing one (its first estimate was wrong: the lattice does not
// fit, the place does) keeps the stair's id once it has replaced the old track.
class StairTracker {
 public:
  explicit StairTracker(StairTrackerParams params = {});

  const StairTrackerParams& params() const { return params_; }
  void setParams(const StairTrackerParams& params) { params_ = params; }

  // One frame at `time` (seconds): `detection` is the per-frame estimate already in the fixed
  // frame (transformEstimate); robot_position is the robot's (target frame origin's) position
  // in the fixed frame, for direction and distance. Frames without a detection only age the
  // tracks. Returns the id of the track the detection was associated with (0: none).
  std::uint32_t update(const StairEstimate& detection, double time,
                       const Eigen::Vector3d& robot_position);

  // The tracked stair to report: the most recently updated confirmed track (ties: more hits),
  // in the fixed frame, with the steps seen in at least min_hits detections; false (and
  // `tracked` cleared) when there is none.
  bool tracked(StairEstimate& tracked, const Eigen::Vector3d& robot_position) const;

  std::size_t trackCount() const { return tracks_.size(); }
  void clear() { tracks_.clear(); }
  // As if new: no tracks, ids from 1 again (time jumped back: a looped bag restarts).
  void reset() {
    tracks_.clear();
    next_id_ = 1;
  }

 private:
  using Track = StairTrack;

  LatticeFit fitLattice(const Track& track, const StairEstimate& detection) const;
  // The confirmed track whose stair the detection lies on (climbing directions within the yaw
  // gate, its lowest nosing within the track's steps, one run of margin, and its width); null
  // when none.
  const Track* trackUnder(const StairEstimate& detection) const;
  // Track `index`, once confirmed, takes over the id of the track it superseded if that one
  // has not been seen since (and removes it). Returns the track's id.
  std::uint32_t inheritId(std::size_t index);
  // Starts a track on the detection; false when the detection is a bad one of a known stair.
  bool start(const StairEstimate& detection, double time);

  StairTrackerParams params_;
  std::vector<Track> tracks_;
  std::uint32_t next_id_ = 1;
};

}  // namespace stairnet
