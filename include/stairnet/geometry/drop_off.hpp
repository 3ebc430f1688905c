#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/drop_edge_line.hpp"
#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

struct DropOffParams {
  // Columns are scanned every `grid` pixels (every row of them); the floor is sampled every
  // `grid` pixels.
  int grid = 4;
  // The floor the robot stands on: the most common height (1 cm bins, within floor_tolerance)
  // of the depth points in this bottom share of the image; at least min_floor_samples of them.
  double floor_rows_share = 0.3;
  int min_floor_samples = 40;
  // A pixel is on that floor within this height (metres, plus the depth noise at its range).
  double floor_tolerance = 0.03;
  // Where the floor ends, the next depth above it in the column must lie at least this much
  // lower (metres): the treads or the floor below, seen past the edge.
  double min_drop = 0.08;
  // ... or the column shows no depth past the floor's end (at least min_gap_rows rows), or only
  // a surface at least farther_ratio times as far away: the lower floor out of the sensor's
  // range. That counts only where the floor ends nearer than max_no_depth_range and is seen at
  // a cosine (ray to its normal) of at least min_no_depth_cosine: farther or more grazing, the
  // sensor itself loses a floor that goes on.
  int min_gap_rows = 8;
  double farther_ratio = 1.3;
  double max_no_depth_range = 5.0;
  double min_no_depth_cosine = 0.1;
  // Pixels a depth sensor loses on either side of a depth edge (the D435's and the generator's:
  // one): the edge lies half-way across them.
  int edge_lost_pixels = 1;
  // The edge is a line: at least min_columns columns' edge points within max_edge_residual
  // (metres, plus the depth noise and half a pixel's footprint at their range) of it, and the
  // dropping columns at least min_column_share of those where the floor ends in view across
  // the line's columns.
  int min_columns = 12;
  double max_edge_residual = 0.03;
  double min_column_share = 0.6;
  // A drop-off lies ahead: the edge's normal within this angle of the camera's heading
  // (horizontal). An edge along the view is a ledge beside the way (a bed's side seen from on
  // it, a landing's open side).
  double max_edge_angle_deg = 45.0;
};

// Where the floor the robot stands on ends at a drop: the top edge of a descending flight whose
// steps are out of view, or a ledge. From the depth alone (no surface labels), so any surface
// source can use it.
struct DropOff {
  bool found = false;
  // The edge line in the target frame, at the floor's height; start on the right looking down.
  Eigen::Vector3d edge_start = Eigen::Vector3d::Constant(kNotEstimated);
  Eigen::Vector3d edge_end = Eigen::Vector3d::Constant(kNotEstimated);
  // Horizontal unit vector across the edge, away from the drop (up the flight).
  Eigen::Vector3d up_flight = Eigen::Vector3d::Constant(kNotEstimated);
  // Height down to the surface seen past the edge where it is horizontal (NaN where none is).
  double drop_height = kNotEstimated;
  int columns = 0;
};

class DropOffDetector {
 public:
  explicit DropOffDetector(DropOffParams params = {}) : params_(params) {}
  const DropOffParams& params() const { return params_; }

  // depth: CV_16UC1 mm or CV_32FC1 m with `intrinsics`; up: unit up in the target frame. Of
  // the floor's straight drop edges the one most nearly ahead of the camera.
  bool detect(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
              const Eigen::Isometry3d& target_from_camera, const Eigen::Vector3d& up,
              DropOff& drop_off);
  // Why the last detect() found none, for diagnostics.
  const char* failureReason() const { return failure_; }

 private:
  template <typename DepthT>
  bool detectTyped(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
                   const Eigen::Isometry3d& target_from_camera, const Eigen::Vector3d& up,
                   DropOff& drop_off);

  DropOffParams params_;
  const char* failure_ = "";
  std::vector<double> heights_;
  std::vector<DropEdgePoint> edge_points_;
  std::vector<int> end_columns_;       // columns where the floor ends in view
  std::vector<double> below_heights_;  // per edge point; NaN where not level
};

// The estimate of a drop-off: detected, step_count 0, descending, the stair frame at the edge's
// centre (x up the flight, away from the drop), distance_to_first_step the horizontal distance
// from the target frame's origin to the edge line.
void fillDropOffEstimate(const DropOff& drop_off, const Eigen::Vector3d& up,
                         StairEstimate& estimate);

// True when every nosing of `estimate` lies nearer the camera than the drop-off's edge by more
// than 10 cm: the floor the depth follows level up to the edge runs under those "steps" (a
// network's stair on a landing's planks or tiles). A flight descending from the edge has its top
// nosing on it.
bool stairLiesBeforeDropOff(const StairEstimate& estimate, const DropOff& drop_off,
                            const Eigen::Isometry3d& target_from_camera);

}  // namespace stairnet
