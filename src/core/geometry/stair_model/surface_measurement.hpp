#pragma once

// Pass 4 of the stair model: fragments -> measured surfaces (plane, position, four edges) in
// the stair frame.

#include <cstdint>
#include <vector>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/plane_fit.hpp"
#include "stairnet/geometry/stair_model.hpp"
#include "stairnet/geometry/strip_edges.hpp"
#include "types.hpp"

namespace stairnet {
namespace stair_passes {

// A surface's pixels re-projected onto its plane along their rays (the mask gives the extent,
// the plane the depth, so depth noise does not blur the edges), in the stair frame: along (x
// for treads, z for risers), lateral (y), whether the pixel is near the image border, and
// (when checked) whether its own depth lies on the plane.
struct Reprojection {
  std::vector<float> along;
  std::vector<float> lateral;
  std::vector<std::uint8_t> on_border;
  std::vector<std::uint8_t> on_plane;
};

// Large surfaces are thinned evenly (indices are in raster order, so every row keeps its share)
// to at most this many points: the edge bands still hold dozens of points each.
constexpr int kMaxEdgePoints = 4000;
constexpr int kMaxAxisPoints = 2000;

// points[indices[0, count)] onto `plane` into `out` (cleared first); on_plane stays empty
// without with_depth_check.
void reproject(const FrameGeometry& frame, const SurfacePoints& points, const int* indices,
               int count, const Plane& plane, const Axes& axes, SurfaceClass surface,
               int max_points, bool with_depth_check, Reprojection& out);

// Tread normals up, riser normals towards the camera (downstairs for a visible riser).
PlaneFitResult orient(PlaneFitResult fit, SurfaceClass surface, const FrameGeometry& frame);

// Measures one class's fragments; keeps its scratch buffers between frames.
class SurfaceMeasurer {
 public:
  explicit SurfaceMeasurer(const PlaneFitParams& plane_fit = {}) : fitter_(plane_fit) {}
  void setPlaneFit(const PlaneFitParams& plane_fit) { fitter_ = RobustPlaneFitter(plane_fit); }

  // Fragments of one surface at the same position (height for treads, x for risers) are one
  // surface seen in pieces: they are merged and refitted. Every surface is measured into `out`
  // (cleared first).
  void measure(const StairModelParams& params, const FrameGeometry& frame,
               const PinholeIntrinsics& intrinsics, const Axes& axes, const SurfaceLayer& layer,
               const std::vector<SurfaceFragment>& fragments, SurfaceClass surface,
               std::vector<Surface>& out);

 private:
  Surface measureOne(const FrameGeometry& frame, double focal, const SurfacePoints& points,
                     const int* indices, int count, const PlaneFitResult& fit, SurfaceClass surface,
                     const Axes& axes);
  void edgesOf(const std::vector<float>& values, Edge& lower, Edge& upper);
  bool refineAlongEdges(Surface& s);

  RobustPlaneFitter fitter_;
  Reprojection reprojection_;
  std::vector<float> edge_values_;
  std::vector<float> edge_scratch_;  // bothEdges' tails
  StripEdgeEstimator strip_edges_;
  std::vector<int> merged_indices_;
};

// Drops treads at or above the camera's height (a tread's top is seen only from above) and
// risers facing sideways (side walls, stringers).
void dropImplausibleSurfaces(const FrameGeometry& frame, const Axes& axes,
                             MeasuredSurfaces& surfaces);

// The surfaces as the debug output reports them (treads first).
void summarise(const MeasuredSurfaces& surfaces, std::vector<SurfaceSummary>& out);

}  // namespace stair_passes
}  // namespace stairnet
