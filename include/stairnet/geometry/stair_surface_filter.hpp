#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "stairnet/class_mask.hpp"
#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/surface_cloud.hpp"

namespace stairnet {

struct StairSurfaceFilterParams {
  // A point lies on a surface when moving it along its camera ray by at most plane_distance +
  // plane_distance_per_m2 * z^2 puts it on the plane (z: the point's depth in the camera; a
  // D435i's depth error lies along the ray and grows with z^2)...
  double plane_distance = 0.02;
  double plane_distance_per_m2 = 0.006;
  // ... and inside the surface's extent widened by this margin (metres): a tread from its
  // nosing to the next riser, a riser from the tread below it to its nosing.
  double extent_margin = 0.015;
  // A riser reaches this far below its nosing at the nosing's own line too (metres): the front
  // face of a tread board that overhangs the riser is riser, not tread.
  double nosing_face_height = 0.05;
  // Extents the estimate leaves open: a top tread seen without its back edge reaches this far
  // behind its nosing, the lowest riser of an estimate without a rise this far down (metres).
  double unknown_depth = 0.5;
  double unknown_rise = 0.3;
  // When the estimate keeps less than this share of the points, the clouds are left as the
  // masks made them (0: never; the masks' extra points are then mostly floor and walls).
  double min_kept_fraction = 0.0;
  // A point moves to the other class only when that class's surface is nearer by more than
  // relabel_margin_per_m2 * z^2 (1.5 sigmas of the depth noise).
  double relabel_margin_per_m2 = 0.003;
};

// Keeps the riser and tread points that lie on a surface of the estimated stair, in their own
// class unless a surface of the other class is clearly nearer than the nearest of their own.
// The network's masks put a thin tread's pixels into the riser below it and label stray
// horizontal patches (the floor) tread; the fitted steps know better. One filter per thread:
// buffers are kept between frames.
class StairSurfaceFilter {
 public:
  explicit StairSurfaceFilter(StairSurfaceFilterParams params = {});

  const StairSurfaceFilterParams& params() const { return params_; }
  void setParams(const StairSurfaceFilterParams& params) { params_ = params; }

  // estimate_from_camera maps the clouds' frame (the depth camera's optical frame) into the
  // estimate's. Without a stair (no step) the clouds are emptied. Returns false and leaves the
  // clouds as they are only when less than min_kept_fraction of the points is kept.
  bool apply(const StairEstimate& estimate, const Eigen::Isometry3d& estimate_from_camera,
             SurfaceClouds& clouds);
  // The same into `kept` (cleared first), leaving `clouds` as they are; `kept` holds no
  // meaningful points when this returns false.
  bool apply(const StairEstimate& estimate, const Eigen::Isometry3d& estimate_from_camera,
             const SurfaceClouds& clouds, SurfaceClouds& kept);

 private:
  // The steps' surfaces in the stair frame (x climbing, z up); float like the clouds.
  struct TreadSurface {
    float z, x_low, x_high;
  };
  struct RiserSurface {
    Eigen::Vector3f normal;
    float offset;
    // The nosing's front face, when the nosing overhangs the riser: the riser's normal through
    // the nosing, from nosing_face_height below the nosing up to it.
    bool has_nosing_face;
    float nosing_offset;
    float z_low, z_high;
  };
  // Distance (metres, along the unit camera ray through the point) from a stair-frame point to
  // the nearest tread / riser whose extent holds it; infinity when none does.
  float treadDistance(const Eigen::Vector3f& stair_point, const Eigen::Vector3f& ray) const;
  float riserDistance(const Eigen::Vector3f& stair_point, const Eigen::Vector3f& ray) const;
  // The class the point is kept in: its mask label, the other class, or -1 (on no surface).
  int classify(const Eigen::Vector3f& camera_point, SurfaceClass labelled,
               const Eigen::Matrix<float, 3, 4>& stair_from_camera) const;
  void keep(const SurfaceClouds& from, int from_class, std::size_t index, int to_class,
            SurfaceClouds& to) const;

  StairSurfaceFilterParams params_;
  std::vector<TreadSurface> treads_;  // by height
  std::vector<RiserSurface> risers_;  // by top height
  SurfaceClouds filtered_;
};

}  // namespace stairnet
