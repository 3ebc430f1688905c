#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

// How far a depth image supports predicted planar patches of a flight, in the stair frame
// (x climbing, y left, z up): the depth pixels of a patch's image box become rays from the
// camera, and a patch is supported by the rays whose measured point lies on it, of those that
// reach it (not stopped in front of it by an occluder). FlightExtender's evidence for a step it
// predicts. Keeps its rays between calls.
class DepthPatchSupport {
 public:
  // Rays whose measured point lies on a patch, of those that reach it.
  struct Support {
    int candidates = 0;
    int on_plane = 0;
    // On-plane points that also lie on a surface meeting the patch at an edge.
    int ambiguous = 0;
  };
  // The planes of the perpendicular surfaces that meet a patch at its two edges (x of risers
  // for a tread, z of treads for a riser); NaN: none. Points on them are no evidence.
  struct Edges {
    double low = kNotEstimated, high = kNotEstimated;
    // Points this close to a plane (metres, or closer than their depth noise) lie on it.
    double band = 0.0;
  };
  // A step's image box: the tread at `height` from nosing_x over one run, the riser below it
  // (one rise, riser_offset behind the nosing), bands of reach beyond both ends, from y_low to
  // y_high.
  struct StepBox {
    double nosing_x = 0.0, height = 0.0, rise = 0.0, run = 0.0, riser_offset = 0.0;
    double reach = 0.0, y_low = 0.0, y_high = 0.0;
  };

  // The camera's position in the stair frame (before sampling).
  void setCamera(const Eigen::Vector3f& camera) { camera_ = camera; }
  const Eigen::Vector3f& camera() const { return camera_; }
  // A surface's depth must tell it from the next step's: the two lie at least this many depth
  // tolerances apart along the ray, or the pixel is no evidence either way.
  void setMinSeparationTolerances(double tolerances) { min_separation_tolerances_ = tolerances; }

  // The depth pixels (CV_16UC1 mm or CV_32FC1 m, `intrinsics`) of the box's image bounding box
  // as rays, on a grid of about max_samples pixels.
  void sampleRays(const PinholeIntrinsics& intrinsics, const cv::Mat& depth,
                  const Eigen::Isometry3d& camera_from_stair, const StepBox& box,
                  double max_samples);
  // How many image pixels each sampled ray stands for.
  double pointWeight() const { return point_weight_; }
  std::size_t rayCount() const { return rays_.size(); }

  // A horizontal patch at `height` (x, y within the limits), seen from above, the surface one
  // `separation` lower its alternative; the on-plane points' heights go to `heights`, their x
  // on the plane to `fronts`, and the x on the plane of the rays that pass it (their point
  // lies behind) to `passing` (all optional).
  Support treadSupport(double height, double x_min, double x_max, double y_min, double y_max,
                       double separation, const Edges& risers, std::vector<float>* heights,
                       std::vector<float>* fronts, std::vector<float>* passing = nullptr) const;
  // A vertical patch at x = `position` facing downstairs, the surface one `separation` farther
  // its alternative; the on-plane points' x go to `positions` (optional).
  Support riserSupport(double position, double z_min, double z_max, double y_min, double y_max,
                       double separation, const Edges& treads, std::vector<float>* positions) const;

 private:
  // The support of a patch with coordinate kNormal = position (see the definition);
  // treadSupport and riserSupport are its two orientations.
  template <int kNormal, int kAlong>
  Support patchSupport(double position, double facing, double along_min, double along_max,
                       double y_min, double y_max, double separation, const Edges& edges,
                       std::vector<float>* positions, std::vector<float>* along_hits,
                       std::vector<float>* along_passes) const;

  std::vector<Eigen::Vector3f> rays_;
  Eigen::Vector3f camera_ = Eigen::Vector3f::Zero();
  double point_weight_ = 1.0;
  double min_separation_tolerances_ = 1.0;
};

}  // namespace stairnet
