#pragma once

// Types the stair model's passes share (StairModelEstimator's internals; not installed).

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stairnet/geometry/plane_fit.hpp"
#include "stairnet/geometry/robust_statistics.hpp"
#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/geometry/surface_segmentation.hpp"

namespace stairnet {
namespace stair_passes {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
// Slack on the plausibility limits for measurement noise (metres).
constexpr double kLimitSlack = 0.005;

// Where one frame is seen from: the depth image's size, the clouds' pixel stride, the camera
// centre and up in the target frame.
struct FrameGeometry {
  cv::Size image_size;
  int stride = 1;
  Eigen::Vector3d camera_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
};

inline Eigen::Vector3d horizontal(const Eigen::Vector3d& v, const Eigen::Vector3d& up) {
  return v - v.dot(up) * up;
}

// The stair frame's axes in the target frame: x climbing (horizontal), y = z cross x, z up.
struct Axes {
  Eigen::Vector3d x, y, z;
  Eigen::Vector3d toFrame(const Eigen::Vector3d& p) const { return {x.dot(p), y.dot(p), z.dot(p)}; }
  Eigen::Vector3d fromFrame(double fx, double fy, double fz) const {
    return fx * x + fy * y + fz * z;
  }
};

inline Axes axesFrom(const Eigen::Vector3d& climb, const Eigen::Vector3d& up) {
  Axes axes;
  axes.z = up;
  axes.x = horizontal(climb, up).normalized();
  axes.y = up.cross(axes.x);
  return axes;
}

// One edge of a surface in the stair frame; at_border: it is (mostly) the image border, not a
// real edge of the surface.
struct Edge {
  bool valid = false;
  double value = kNotEstimated;
  double stddev = kNotEstimated;
  bool at_border = false;

  bool real() const { return valid && !at_border; }
};

// A tread or riser (possibly merged from fragments of several image components).
struct Surface {
  SurfaceClass surface = kTread;
  PlaneFitResult fit;
  int point_count = 0;
  // Treads: x edges (low = front = nosing side); risers: z edges (low = bottom).
  Edge low_edge, high_edge;
  // Lateral (stair-frame y) edges.
  Edge right_edge, left_edge;
  // Treads: plane height at the centroid; risers: plane x at the centroid.
  double position = 0.0;
  double position_stddev = 0.0;
  double lateral_centre = 0.0;
};

// One class's points and their segmentation (kept between frames: no reallocation when warm).
struct SurfaceLayer {
  SurfacePoints points;
  SurfaceSegmenter segmenter;
};

// The frame's measured surfaces, each list in no particular order.
struct MeasuredSurfaces {
  std::vector<Surface> treads;
  std::vector<Surface> risers;
};

// One step while it is assembled, in climbing order.
struct StepBuild {
  int tread = -1;  // index into MeasuredSurfaces::treads, -1: none
  int riser = -1;  // index into MeasuredSurfaces::risers, -1: none
  double height = 0.0;
  double height_stddev = 0.0;
  double nosing_x = 0.0;
  double nosing_stddev = 0.0;
  bool nosing_valid = false;
  // False when the height is inferred (a riser whose top the image border cuts): its rises are
  // not measured.
  bool height_measured = true;
  // False when the depth shows no floor at its riser's foot (out of view, or hidden by
  // something nearer): the riser's bottom edge is no foot, so its rise is not measured.
  bool riser_foot_seen = true;
  bool nosing_from_line = false;
  // The robust spread of the frame's tread-riser pairs' overhangs (NosingOffsets); NaN with
  // fewer than two pairs.
  double overhang_spread = kNotEstimated;
  double y_low = 0.0, y_high = 0.0;
  double width = kNotEstimated, width_stddev = kNotEstimated;
  // The lateral edges' uncertainties, and whether each is where the view ends.
  double y_low_stddev = kNotEstimated, y_high_stddev = kNotEstimated;
  bool y_low_at_border = true, y_high_at_border = true;
};

inline double hypot3(double a, double b, double c) { return std::sqrt(a * a + b * b + c * c); }

}  // namespace stair_passes
}  // namespace stairnet
