#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "stairnet/geometry/plane.hpp"

namespace stairnet {

constexpr double kNotEstimated = std::numeric_limits<double>::quiet_NaN();
// The value, or `fallback` where it was not estimated (NaN) or is infinite.
inline double finiteOr(double value, double fallback) {
  return std::isfinite(value) ? value : fallback;
}

// Same values as StairModel.msg's DIRECTION_* constants.
enum class StairDirection : std::uint8_t { kUnknown = 0, kAscending = 1, kDescending = 2 };
const char* stairDirectionName(StairDirection direction);

// What a step (or a stair) was found from: the network's masks, the depth surface classifier's
// labels, or both (the two found it at the same place). Same values as StairStep.msg's and
// StairModel.msg's SOURCE_* constants.
enum class EvidenceSource : std::uint8_t { kNone = 0, kNetwork = 1, kDepth = 2, kBoth = 3 };
const char* evidenceSourceName(EvidenceSource source);

// One step, in the estimate's frame. A step is a tread and the riser below its front edge; its
// nosing is the tread's front edge (the top of that riser). Unknown values are NaN.
struct StairStepEstimate {
  // 0 = the step nearest the robot (as StairStep.msg).
  int index = 0;
  // rise: height between this step's tread and the surface before it in walking order (the
  // floor the robot stands on for index 0), always positive; run: tread depth along the
  // climbing direction (nosing to the next nosing); width: extent along the nosing.
  double rise = kNotEstimated;
  double run = kNotEstimated;
  double width = kNotEstimated;
  double rise_stddev = kNotEstimated;
  double run_stddev = kNotEstimated;
  double width_stddev = kNotEstimated;
  // Nosing endpoints; start is on the stair frame's -y side (the right, looking upstairs).
  Eigen::Vector3d nosing_start = Eigen::Vector3d::Constant(kNotEstimated);
  Eigen::Vector3d nosing_end = Eigen::Vector3d::Constant(kNotEstimated);
  // Tread normal points up, riser normal downstairs (towards a robot below it).
  bool has_tread = false;
  bool has_riser = false;
  Plane tread_plane;
  Plane riser_plane;
  int tread_point_count = 0;
  int riser_point_count = 0;
  // One-sigma position of the riser plane along its normal (metres); NaN where the riser plane
  // was not fitted to this frame's points (no riser, or a predicted one).
  double riser_stddev = kNotEstimated;
  // How far the tread's (riser's) own plane, fitted freely to its points, turns from level
  // (vertical), degrees; NaN where the surface was not seen or its free fit is not defined
  // (depth noise larger than the surface's extent). For the plausibility gate.
  double tread_tilt_deg = kNotEstimated;
  double riser_tilt_deg = kNotEstimated;
  // The riser's seen height (its top edge down to its bottom edge); NaN where either edge is
  // not the riser's own (the image border cuts it, or no riser).
  double riser_height = kNotEstimated;
  // Height of the tread above the first nosing and nosing position along the climbing
  // direction from the first nosing (the stair frame's z and x), metres.
  double height = 0.0;
  double nosing_x = 0.0;
  // How far the tread was seen behind its nosing (for drawing when run is unknown), metres.
  double visible_depth = kNotEstimated;
  // True when a convex stair line contributed to the nosing.
  bool nosing_from_line = false;
  // How far the frame's tread front edges disagree with its riser faces: the robust spread
  // (1.4826 MAD) of the overhangs (riser face less tread front edge) of its tread-riser pairs,
  // metres; NaN with fewer than two pairs. The overhang is one stair's, so a spread is the
  // masks' edges scattering, which the points' own sigmas do not show (edgeUncertainties adds it
  // to the nosing's).
  double overhang_spread = kNotEstimated;
  // The tread's outline edges, for footholds. One-sigma position uncertainties (metres): the
  // nosing along the climbing direction; the back edge (nosing + run when the run is known, so
  // both their errors add; otherwise the tread's visible end); the sides at nosing_start and
  // nosing_end, sideways.
  double nosing_stddev = kNotEstimated;
  double back_stddev = kNotEstimated;
  double start_side_stddev = kNotEstimated;
  double end_side_stddev = kNotEstimated;
  // True where that edge of the outline is where the view ends (the image border, or a side
  // that was not measured), not the step's own edge: the tread may go on beyond it.
  bool back_at_border = false;
  bool start_side_at_border = false;
  bool end_side_at_border = false;
  // Which evidence found this step (StairModelFusion; the estimator alone: the network's).
  EvidenceSource source = EvidenceSource::kNetwork;

  Eigen::Vector3d nosingCentre() const { return 0.5 * (nosing_start + nosing_end); }
};

// The stair seen in one frame (or tracked), in one frame of reference (the target frame, or the
// fixed frame after transformEstimate). Fills StairModel.msg.
struct StairEstimate {
  bool detected = false;
  // True when the frame's gravity was known (from tf or the IMU); false when the "up" direction
  // was taken from the treads themselves.
  bool gravity_aligned = false;
  // [0, 1]: grows with the number of consistent steps and the planes' inlier ratios.
  double confidence = 0.0;
  StairDirection direction = StairDirection::kUnknown;
  // Which evidence the stair came from: kBoth when any of its steps was found by both.
  EvidenceSource source = EvidenceSource::kNetwork;
  int step_count = 0;
  // A drop-off: only the top edge of a descending flight (or a ledge) is in view. Then
  // step_count is 0, direction descending, the stair frame sits at the edge's centre and
  // distance_to_first_step is the distance to the edge; drop_height is the height down to the
  // surface seen past it (NaN where none was seen).
  bool drop_off = false;
  Eigen::Vector3d drop_edge_start = Eigen::Vector3d::Constant(kNotEstimated);
  Eigen::Vector3d drop_edge_end = Eigen::Vector3d::Constant(kNotEstimated);
  double drop_height = kNotEstimated;
  double mean_rise = kNotEstimated;
  double mean_run = kNotEstimated;
  double width = kNotEstimated;
  double mean_rise_stddev = kNotEstimated;
  double mean_run_stddev = kNotEstimated;
  double width_stddev = kNotEstimated;
  // Horizontal distance from the frame's origin to the first nosing, along the climbing
  // direction (metres).
  double distance_to_first_step = kNotEstimated;
  // frame_from_stair: origin at the first nosing's centre, x along the climbing direction
  // (horizontal, upstairs), z up (against gravity), y = z cross x.
  Eigen::Isometry3d stair_pose = Eigen::Isometry3d::Identity();
  // Nearest first.
  std::vector<StairStepEstimate> steps;
  // Points of the surfaces that made up the steps.
  int riser_point_count = 0;
  int tread_point_count = 0;
  // 0 per frame; the track's id after StairTracker.
  std::uint32_t stair_id = 0;

  void clear();
  // No stair, but what the frame knew of gravity stays (gravity_aligned).
  void clearKeepingGravity();
  // Climbing direction (stair frame x) and up (stair frame z) in the estimate's frame.
  Eigen::Vector3d climbDirection() const { return stair_pose.linear().col(0); }
  Eigen::Vector3d up() const { return stair_pose.linear().col(2); }
};

// The estimate in another frame: new_from_old maps points of the estimate's frame (e.g.
// odom_from_base_link). Distances, rises and runs do not change; distance_to_first_step is
// recomputed from the new origin only when recompute_distance is true (it is measured from the
// robot, which is not the fixed frame's origin).
StairEstimate transformEstimate(const StairEstimate& estimate,
                                const Eigen::Isometry3d& new_from_old,
                                bool recompute_distance = false);

}  // namespace stairnet
