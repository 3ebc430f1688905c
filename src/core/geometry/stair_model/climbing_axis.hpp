#pragma once

// Pass 3 of the stair model: the climbing axis and its sign, from the fragments.

#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "stairnet/geometry/stair_model.hpp"
#include "surface_measurement.hpp"
#include "types.hpp"

namespace stairnet {
namespace stair_passes {

// The stair frame's axes (x climbing) and the sign that turned them: +1 when the surfaces rise
// along x as first found, -1 when the axis was reversed for that, 0 when unknown (x then
// points away from the camera or its visible risers).
struct ClimbingAxis {
  Axes axes;
  int sign = 0;
};

// Finds the climbing axis; keeps its scratch buffers between frames.
class ClimbingAxisFinder {
 public:
  // The risers' horizontal normals give the axis when there are risers; otherwise the camera's
  // view, turned to the treads' edges. Its sign: the surfaces' heights rise along it.
  ClimbingAxis find(const StairModelParams& params, const FrameGeometry& frame,
                    const Eigen::Isometry3d& target_from_camera, const SurfaceLayer& treads,
                    const std::vector<SurfaceFragment>& tread_fragments,
                    const std::vector<SurfaceFragment>& riser_fragments);

 private:
  Eigen::Vector3d refineFromTreadEdges(const FrameGeometry& frame, const SurfaceLayer& treads,
                                       const std::vector<SurfaceFragment>& fragments,
                                       Eigen::Vector3d axis);
  void addEdgeSlopes(const FrameGeometry& frame, const SurfaceLayer& treads,
                     const SurfaceFragment& fragment, const Axes& axes);
  int climbSign(const StairModelParams& params, const FrameGeometry& frame,
                const Eigen::Vector3d& axis, bool axis_from_risers,
                const std::vector<SurfaceFragment>& tread_fragments,
                const std::vector<SurfaceFragment>& riser_fragments);

  struct FragmentCentre {
    double along, height, weight;
  };
  Reprojection reprojection_;
  std::vector<float> edge_values_;
  std::vector<double> bin_x_;
  std::vector<int> bin_count_;
  std::vector<double> bin_y_;
  std::vector<double> slopes_;
  std::vector<double> pair_slopes_;
  std::vector<std::pair<double, double>> weighted_slopes_;  // (slope, weight)
  std::vector<FragmentCentre> centres_;
};

}  // namespace stair_passes
}  // namespace stairnet
