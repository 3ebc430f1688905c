#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "stairnet/synth/scene_parameters.hpp"

namespace stairnet {
namespace synth {

// normal . p = offset, normal a unit vector pointing out of the solid (into free space).
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  double signedDistance(const Eigen::Vector3d& point) const { return normal.dot(point) - offset; }
};
// The plane in frame B, given in frame A and b_from_a.
Plane transformPlane(const Plane& plane, const Eigen::Isometry3d& b_from_a);

struct Segment3 {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
};

// Positions along a flight in the stair frame (see StairShape); steps are 1-based, step 0 is
// the lower floor. The scene builder and the ground truth both use these, so they agree.
class StairLayout {
 public:
  explicit StairLayout(const StairShape& shape) : shape_(shape) {}

  // x of the front edge (nosing) of step k's tread; the steps above a mid-flight landing are
  // further on by the landing's depth minus run.
  double nosingX(int step) const {
    const int landing = shape_.mid_landing_step;
    const double beyond_landing =
        landing > 0 && step > landing ? shape_.mid_landing_depth - shape_.run : 0.0;
    return (step - 1) * shape_.run + beyond_landing;
  }
  // x of step k's riser face (an open riser's: the tread board's front, no overhang).
  double riserX(int step) const { return nosingX(step) + (hasRiser(step) ? shape_.nosing : 0.0); }
  // Height of step k's tread (step 0: the lower floor, at -rise).
  double treadHeight(int step) const { return (step - 1) * shape_.rise; }
  // Where step k's tread ends: the next riser, or the landing's back wall for the top step.
  double treadEndX(int step) const {
    return step >= shape_.step_count ? nosingX(step) + shape_.landing_depth : riserX(step + 1);
  }
  // Whether step k has a riser board (open risers: only the upper floor's edge, step N).
  bool hasRiser(int step) const { return !shape_.open_risers || step >= shape_.step_count; }
  // Thickness of step k's tread board: with an overhang or an open riser (else 0, solid step).
  double boardThickness(int step) const {
    return shape_.nosing > 0.0 || !hasRiser(step) ? shape_.nosing_thickness : 0.0;
  }
  // Top of step k's riser face: below the tread board when there is an overhang.
  double riserTop(int step) const {
    return treadHeight(step) - (shape_.nosing > 0.0 ? shape_.nosing_thickness : 0.0);
  }
  double floorHeight() const { return treadHeight(0); }
  double halfWidth() const { return 0.5 * shape_.width; }

 private:
  StairShape shape_;
};

struct StepGeometry {
  int index = 1;  // 1 = bottom step; step_count = the upper landing
  Plane riser;    // the vertical front face
  Plane tread;    // the horizontal top face
  // Front face of the tread board's overhang (only when nosing > 0; same normal as the riser).
  Plane nosing_face;
  Segment3 nosing;   // convex line: front top edge of the tread, left (+y) end first
  Segment3 concave;  // concave line: where the riser meets the surface below it
  // z range of the riser face; an open riser's is the tread board's front (labelled riser).
  double riser_bottom = 0.0, riser_top = 0.0;
  // run, or a landing's depth (the top step's, a mid-flight landing's)
  double tread_depth = 0.0;
  // No riser board: the riser plane is the tread board's front and there is no concave line.
  bool open_riser = false;
};

// Everything about the flight that ground truth reports. Planes and lines are in the stair
// frame; world_from_stair places it in the world (odom) frame.
struct StairGeometry {
  StairShape shape;
  StairDirection direction = StairDirection::kAscending;
  std::vector<StepGeometry> steps;
  Eigen::Isometry3d world_from_stair = Eigen::Isometry3d::Identity();
};

// Fills `geometry` (reusing its vectors).
void makeStairGeometry(const StairShape& shape, StairDirection direction,
                       const Eigen::Isometry3d& world_from_stair, StairGeometry& geometry);

}  // namespace synth
}  // namespace stairnet
