#include "climbing_axis.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/geometry/robust_statistics.hpp"

namespace stairnet {
namespace stair_passes {
namespace {

// Initial climbing axis (unsigned): the risers' horizontal normals when there are risers
// (pointing away from the camera: upstairs), else the camera's horizontal viewing direction.
Eigen::Vector3d initialClimbAxis(const FrameGeometry& frame,
                                 const Eigen::Isometry3d& target_from_camera,
                                 const std::vector<SurfaceFragment>& tread_fragments,
                                 const std::vector<SurfaceFragment>& riser_fragments,
                                 bool& from_risers) {
  const Eigen::Vector3d& up = frame.up;
  // Weighted by inliers times inlier ratio: a clean single riser counts more than a merged
  // component whose plane is a compromise.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const SurfaceFragment& f : riser_fragments) {
    const Eigen::Vector3d away = -horizontal(orient(f.fit, kRiser, frame).plane.normal, up);
    if (away.norm() > 1e-6) sum += f.fit.inlier_count * f.inlierRatio() * away.normalized();
  }
  from_risers = sum.norm() > 1e-6;
  if (from_risers) return sum.normalized();
  Eigen::Vector3d forward = horizontal(target_from_camera.linear() * Eigen::Vector3d::UnitZ(), up);
  if (forward.norm() < 0.1) {
    // Looking straight down: towards the treads instead.
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const SurfaceFragment& f : tread_fragments) centre += f.fit.centroid;
    if (!tread_fragments.empty()) centre /= static_cast<double>(tread_fragments.size());
    forward = horizontal(centre - frame.camera_centre, up);
  }
  if (forward.norm() < 1e-9) forward = horizontal(Eigen::Vector3d::UnitX(), up);
  if (forward.norm() < 1e-9) forward = horizontal(Eigen::Vector3d::UnitY(), up);
  return forward.normalized();
}

// The weighted median of (slope, weight) pairs; `weighted` is sorted.
double weightedMedian(std::vector<std::pair<double, double>>& weighted) {
  std::sort(weighted.begin(), weighted.end());
  double total = 0.0;
  for (const auto& w : weighted) total += w.second;
  double accumulated = 0.0, slope = weighted.front().first;
  for (const auto& w : weighted) {
    accumulated += w.second;
    slope = w.first;
    if (accumulated >= 0.5 * total) break;
  }
  return slope;
}

}  // namespace

// Per lateral bin of the tread the nearest and farthest reprojected point, and a Theil-Sen line
// through each of the two edges: their slopes (x over y) into weighted_slopes_.
void ClimbingAxisFinder::addEdgeSlopes(const FrameGeometry& frame, const SurfaceLayer& treads,
                                       const SurfaceFragment& f, const Axes& axes) {
  const Reprojection& r = reprojection_;
  reproject(frame, treads.points, treads.segmenter.indicesOf(f), f.count, f.fit.plane, axes, kTread,
            kMaxAxisPoints, false, reprojection_);
  // (reproject thins large treads; per-bin extremes need only a few points per bin.)
  if (r.lateral.size() < 50) return;
  edge_values_.assign(r.lateral.begin(), r.lateral.end());
  const double y_lo = quantile(edge_values_, 0.02);
  const double y_hi = quantile(edge_values_, 0.98);
  const double span = y_hi - y_lo;
  if (!(span > 0.1)) return;
  const int bins = std::clamp(static_cast<int>(span / 0.04), 4, 40);
  bin_x_.assign(static_cast<std::size_t>(bins) * 2, 0.0);
  bin_count_.assign(static_cast<std::size_t>(bins), 0);
  for (std::size_t i = 0; i < r.lateral.size(); ++i) {
    const int b = static_cast<int>((r.lateral[i] - y_lo) / span * bins);
    if (b < 0 || b >= bins) continue;
    const double x = r.along[i];
    double& lo = bin_x_[static_cast<std::size_t>(2 * b)];
    double& hi = bin_x_[static_cast<std::size_t>(2 * b + 1)];
    if (bin_count_[static_cast<std::size_t>(b)]++ == 0) {
      lo = hi = x;
    } else {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  for (int side = 0; side < 2; ++side) {
    bin_y_.clear();
    slopes_.clear();
    for (int b = 0; b < bins; ++b) {
      if (bin_count_[static_cast<std::size_t>(b)] < 3) continue;
      bin_y_.push_back(y_lo + (b + 0.5) * span / bins);
      slopes_.push_back(bin_x_[static_cast<std::size_t>(2 * b + side)]);
    }
    if (bin_y_.size() < 4) continue;
    const double slope = theilSenSlope(bin_y_, slopes_, pair_slopes_);
    if (std::isfinite(slope)) {
      weighted_slopes_.emplace_back(slope, static_cast<double>(bin_y_.size()));
    }
  }
}

// Tread edges run along the nosings: the weighted median of the edges' slopes turns the axis.
// Used when no riser gives the axis (descending stairs).
Eigen::Vector3d ClimbingAxisFinder::refineFromTreadEdges(
    const FrameGeometry& frame, const SurfaceLayer& treads,
    const std::vector<SurfaceFragment>& fragments, Eigen::Vector3d axis) {
  for (int iteration = 0; iteration < 3; ++iteration) {
    const Axes axes = axesFrom(axis, frame.up);
    weighted_slopes_.clear();
    for (const SurfaceFragment& f : fragments) addEdgeSlopes(frame, treads, f, axes);
    if (weighted_slopes_.empty()) break;
    const double slope = weightedMedian(weighted_slopes_);
    // Edge x = a + slope * y: the nosing runs along (slope, 1), the axis turns to (1, -slope).
    axis = (axes.x - slope * axes.y).normalized();
    if (std::abs(slope) < 1e-4) break;
  }
  return axis;
}

// +1 when the stair climbs along +axis, -1 along -axis, 0 when unknown. Every pair of
// surfaces (treads and risers) at clearly different heights votes with the sign of its
// (position along the axis) x (height) difference, weighted by the smaller one's inliers: a
// stair's surfaces rise along the climbing direction, and one stray fragment (a wall top, a
// landing beside the flight) is outvoted by the pairs of the real steps instead of tipping a
// mean.
int ClimbingAxisFinder::climbSign(const StairModelParams& params, const FrameGeometry& frame,
                                  const Eigen::Vector3d& axis, bool axis_from_risers,
                                  const std::vector<SurfaceFragment>& tread_fragments,
                                  const std::vector<SurfaceFragment>& riser_fragments) {
  centres_.clear();
  for (const auto* list : {&tread_fragments, &riser_fragments}) {
    for (const SurfaceFragment& f : *list) {
      centres_.push_back({axis.dot(f.fit.centroid), frame.up.dot(f.fit.centroid),
                          static_cast<double>(f.fit.inlier_count)});
    }
  }
  double vote = 0.0;
  for (std::size_t i = 0; i < centres_.size(); ++i) {
    for (std::size_t j = i + 1; j < centres_.size(); ++j) {
      const double dh = centres_[j].height - centres_[i].height;
      const double dx = centres_[j].along - centres_[i].along;
      if (std::abs(dh) < 0.5 * params.min_rise || std::abs(dx) < 1e-6) continue;
      vote += ((dh > 0.0) == (dx > 0.0) ? 1.0 : -1.0) *
              std::min(centres_[i].weight, centres_[j].weight);
    }
  }
  if (vote != 0.0) return vote > 0.0 ? 1 : -1;
  // No pair at different heights: visible risers face downstairs, and the riser axis already
  // points away from them.
  return axis_from_risers ? 1 : 0;
}

ClimbingAxis ClimbingAxisFinder::find(const StairModelParams& params, const FrameGeometry& frame,
                                      const Eigen::Isometry3d& target_from_camera,
                                      const SurfaceLayer& treads,
                                      const std::vector<SurfaceFragment>& tread_fragments,
                                      const std::vector<SurfaceFragment>& riser_fragments) {
  bool axis_from_risers = false;
  Eigen::Vector3d axis = initialClimbAxis(frame, target_from_camera, tread_fragments,
                                          riser_fragments, axis_from_risers);
  if (!axis_from_risers) axis = refineFromTreadEdges(frame, treads, tread_fragments, axis);
  ClimbingAxis result;
  result.sign = climbSign(params, frame, axis, axis_from_risers, tread_fragments, riser_fragments);
  result.axes = axesFrom(result.sign < 0 ? -axis : axis, frame.up);
  return result;
}

}  // namespace stair_passes
}  // namespace stairnet
