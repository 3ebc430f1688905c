#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "stairnet/geometry/plane.hpp"

namespace stairnet {

struct PlaneFitParams {
  // Least-median-of-squares hypotheses (3 random points each) tried before the refit.
  int hypotheses = 48;
  // Residuals of each hypothesis are ranked on at most this many points of the surface.
  int score_sample = 192;
  // Inliers: |residual| <= max(min_inlier_distance, inlier_sigmas * robust sigma), where the
  // robust sigma comes from the median residual (1.4826 * median |r|).
  double inlier_sigmas = 3.0;
  double min_inlier_distance = 0.004;
  // ... and at most this (the stair model bounds a surface's residuals by distance instead:
  // SegmentationParams::max_residual_rms).
  double max_inlier_distance = 10.0;
  // Least-squares refits on the inliers, each re-selecting the inliers.
  int refits = 2;
  // Surfaces with more points are fitted on an even thinning to at most this many (a thousand
  // points pin a plane's offset to a few percent of the depth noise).
  int max_fit_points = 1024;
  std::uint32_t seed = 0x5eed;
};

// Optional prior on the normal, relative to `direction` (up): parallel (a tread) or
// perpendicular (a riser). Unconstrained, hypotheses farther than max_angle_rad from it are not
// considered. Constrained, every plane is exactly parallel / perpendicular: a thin or distant
// surface whose depth noise exceeds its own extent still gets the right orientation, and
// max_angle_rad only judges plausibility (see PlaneFitResult::free_tilt_rad).
struct NormalPrior {
  enum class Kind { kNone, kParallel, kPerpendicular } kind = Kind::kNone;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
  double max_angle_rad = 0.0;
  bool constrained = false;

  bool accepts(const Eigen::Vector3d& normal) const;
  // Angle between the normal and the prior's ideal orientation (0 for kNone).
  double tilt(const Eigen::Vector3d& normal) const;
};

// A free fit whose flatness (PlaneFitResult::free_flatness) is below this is no plane: the depth
// noise is as large as the surface's extent.
constexpr double kMinFreeFitFlatness = 3.0;

struct PlaneFitResult {
  bool valid = false;
  Plane plane;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int point_count = 0;
  int inlier_count = 0;
  // RMS of the inliers' residuals, metres.
  double residual_rms = 0.0;
  // One-sigma uncertainty of the plane's offset at the centroid (residual_rms / sqrt(inliers)).
  double offset_stddev = 0.0;
  // One-sigma tilt uncertainty of the normal, radians.
  double normal_stddev = 0.0;
  // The unconstrained least-squares plane of the final inliers: its normal, that normal's angle
  // from the prior's orientation, its residual RMS and its flatness (in-plane spread over
  // thickness, sqrt of the covariance's second over its smallest eigenvalue; ~1 when depth
  // noise exceeds the surface's own extent, so that its normal means nothing).
  Eigen::Vector3d free_normal = Eigen::Vector3d::UnitZ();
  double free_tilt_rad = 0.0;
  double free_residual_rms = 0.0;
  double free_flatness = 0.0;

  // False when the surface is clearly a plane at another angle than the prior allows (a ramp
  // or a wall seen as a tread): the free fit is well defined, outside max_angle_rad, and fits
  // clearly better than the constrained one. Depth noise stretches a thin, distant surface along
  // the viewing rays into a fake plane that contains them: a free normal nearly perpendicular to
  // view_direction (the unit direction from the camera) is not trusted.
  bool plausible(const NormalPrior& prior, const Eigen::Vector3d& view_direction) const {
    const bool free_fit_trusted = free_flatness >= kMinFreeFitFlatness &&
                                  residual_rms >= 1.5 * free_residual_rms &&
                                  std::abs(free_normal.dot(view_direction)) >= 0.35;
    return prior.kind == NormalPrior::Kind::kNone || free_tilt_rad <= prior.max_angle_rad ||
           !free_fit_trusted;
  }
};

// Robust plane: least median of squares on a sample, then least-squares refits on the inliers
// (smallest eigenvector of the inliers' covariance). Keeps its scratch buffers between calls.
class RobustPlaneFitter {
 public:
  explicit RobustPlaneFitter(PlaneFitParams params = {});

  const PlaneFitParams& params() const { return params_; }

  // Fits the points[indices[i]]. inlier_flags (optional) receives 1 for the inliers of the final
  // fit, in the order of `indices`.
  PlaneFitResult fit(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                     const NormalPrior& prior = {},
                     std::vector<std::uint8_t>* inlier_flags = nullptr) {
    return fit(points, indices.data(), indices.size(), prior, inlier_flags);
  }
  PlaneFitResult fit(const std::vector<Eigen::Vector3f>& points, const int* indices,
                     std::size_t count, const NormalPrior& prior = {},
                     std::vector<std::uint8_t>* inlier_flags = nullptr);

 private:
  // |normal . p + offset| of every sample point into residuals_; how many are below `below`.
  // residuals_nan_ tells whether any is NaN.
  std::size_t sampleResiduals(const Eigen::Vector3f& normal, float offset, float below);
  // The residuals_' median, the value std::nth_element puts at the middle, from those below
  // `bound` alone (more than half of them must be; INFINITY: all). Reorders residuals_.
  float medianResidual(float bound = INFINITY);

  PlaneFitParams params_;
  std::mt19937 rng_;
  std::vector<int> sample_;
  std::vector<float> sample_x_, sample_y_, sample_z_;
  std::vector<float> residuals_;
  bool residuals_nan_ = false;
  std::vector<float> select_scratch_;
};

// Least-squares plane through the given points (smallest eigenvector of their covariance);
// invalid when fewer than 3 points or all collinear.
PlaneFitResult fitPlaneLeastSquares(const std::vector<Eigen::Vector3f>& points,
                                    const std::vector<int>& indices);
PlaneFitResult fitPlaneLeastSquares(const std::vector<Eigen::Vector3f>& points, const int* indices,
                                    std::size_t count);

}  // namespace stairnet
