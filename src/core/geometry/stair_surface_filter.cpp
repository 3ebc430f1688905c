#include "stairnet/geometry/stair_surface_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "stairnet/class_mask.hpp"

namespace stairnet {
namespace {

// A nosing less than this in front of its riser's plane (metres) has no front face of its own.
constexpr double kMinOverhang = 0.005;
// Rays at a more grazing angle to a surface count as at this one (cosine to its normal): the
// distance along them grows without bound.
constexpr float kMinIncidence = 0.1f;

}  // namespace

StairSurfaceFilter::StairSurfaceFilter(StairSurfaceFilterParams params) : params_(params) {}

bool StairSurfaceFilter::apply(const StairEstimate& estimate,
                               const Eigen::Isometry3d& estimate_from_camera,
                               SurfaceClouds& clouds) {
  if (!apply(estimate, estimate_from_camera, clouds, filtered_)) return false;
  // Swapped member by member (a PointCloud swaps its buffers; std::swap of the whole would
  // copy them): the old buffers become next frame's scratch.
  clouds.riser.swap(filtered_.riser);
  clouds.tread.swap(filtered_.tread);
  clouds.riser_pixels.swap(filtered_.riser_pixels);
  clouds.tread_pixels.swap(filtered_.tread_pixels);
  return true;
}

bool StairSurfaceFilter::apply(const StairEstimate& estimate,
                               const Eigen::Isometry3d& estimate_from_camera,
                               const SurfaceClouds& clouds, SurfaceClouds& kept) {
  kept.clear();
  kept.colored_by_class = clouds.colored_by_class;
  if (!estimate.detected || estimate.steps.empty()) {
    // No stair: no point lies on one.
    finishCloud(kept.riser);
    finishCloud(kept.tread);
    return true;
  }
  const Eigen::Isometry3d stair_from_estimate = estimate.stair_pose.inverse();
  treads_.clear();
  risers_.clear();
  for (const StairStepEstimate& step : estimate.steps) {
    TreadSurface tread;
    tread.z = static_cast<float>(step.height);
    tread.x_low = static_cast<float>(step.nosing_x);
    // Its depth: the run to the next nosing, else as far as it was seen, else a typical run.
    tread.x_high = static_cast<float>(
        step.nosing_x +
        finiteOr(step.run,
                 finiteOr(step.visible_depth, finiteOr(estimate.mean_run, params_.unknown_depth))));
    treads_.push_back(tread);
    // Without a fitted riser, the riser is the vertical plane through the nosing.
    const Plane plane = step.has_riser ? step.riser_plane.transformed(stair_from_estimate)
                                       : Plane{Eigen::Vector3d::UnitX(), -step.nosing_x};
    // The riser below a nosing reaches down to the next lower tread (order-independent: a
    // step's own rise is measured in walking order), or by the mean rise for the lowest step.
    double below = -std::numeric_limits<double>::infinity();
    for (const StairStepEstimate& other : estimate.steps) {
      if (other.height < step.height - 1e-6) below = std::max(below, other.height);
    }
    const double rise = std::isfinite(below) ? step.height - below
                                             : finiteOr(estimate.mean_rise,
                                                        finiteOr(step.rise, params_.unknown_rise));
    RiserSurface riser;
    riser.normal = plane.normal.cast<float>();
    riser.offset = static_cast<float>(plane.offset);
    // The nosing's front face (a tread board's edge, vertical like the riser and part of it)
    // stands in front of a set-back riser: the same normal through the nosing. Only in front:
    // a nosing placed behind the riser plane is no face.
    const Eigen::Vector3d nosing(step.nosing_x, 0.0, step.height);
    riser.has_nosing_face = plane.signedDistance(nosing) > kMinOverhang;
    riser.nosing_offset = static_cast<float>(-plane.normal.dot(nosing));
    riser.z_low = static_cast<float>(step.height - rise);
    riser.z_high = static_cast<float>(step.height);
    risers_.push_back(riser);
  }
  // The next riser behind the top tread, where the tread ends: not in the estimate (its top is
  // out of view or it has too few points), but the mask's riser pixels there are riser, not the
  // tread below them.
  const auto top = std::max_element(
      estimate.steps.begin(), estimate.steps.end(),
      [](const StairStepEstimate& a, const StairStepEstimate& b) { return a.height < b.height; });
  {
    const TreadSurface& tread = treads_[static_cast<std::size_t>(top - estimate.steps.begin())];
    RiserSurface next;
    next.normal = -Eigen::Vector3f::UnitX();
    next.offset = tread.x_high;
    next.has_nosing_face = false;
    next.nosing_offset = next.offset;
    next.z_low = tread.z;
    next.z_high =
        static_cast<float>(top->height + finiteOr(estimate.mean_rise, params_.unknown_rise));
    risers_.push_back(next);
  }
  // Sorted by height, so that a point looks only at the surfaces near its own height.
  std::sort(treads_.begin(), treads_.end(),
            [](const TreadSurface& a, const TreadSurface& b) { return a.z < b.z; });
  std::sort(risers_.begin(), risers_.end(),
            [](const RiserSurface& a, const RiserSurface& b) { return a.z_high < b.z_high; });

  const Eigen::Matrix<float, 3, 4> stair_from_camera =
      (stair_from_estimate * estimate_from_camera).matrix().topRows<3>().cast<float>();
  for (const SurfaceClass from : {kRiser, kTread}) {
    const SurfaceCloud& cloud = from == kRiser ? clouds.riser : clouds.tread;
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      const SurfacePoint& point = cloud.points[i];
      const int to = classify(point.getVector3fMap(), from, stair_from_camera);
      if (to >= 0) keep(clouds, from, i, to, kept);
    }
  }
  // Optionally, a stair on which most points do not lie counts as a wrong fit and the masks
  // stand.
  const std::size_t points_in = clouds.riser.size() + clouds.tread.size();
  const std::size_t points_kept = kept.riser.size() + kept.tread.size();
  if (static_cast<double>(points_kept) <
      params_.min_kept_fraction * static_cast<double>(points_in)) {
    return false;
  }
  finishCloud(kept.riser);
  finishCloud(kept.tread);
  return true;
}

float StairSurfaceFilter::treadDistance(const Eigen::Vector3f& p,
                                        const Eigen::Vector3f& ray) const {
  // Walk out from the point's height: a tread's distance is its height difference (over the
  // ray's incidence, the same for all treads), so the walk ends where that alone is no nearer
  // than the best tread whose extent holds the point.
  const auto margin = static_cast<float>(params_.extent_margin);
  const auto above =
      std::lower_bound(treads_.begin(), treads_.end(), p.z(),
                       [](const TreadSurface& tread, float z) { return tread.z < z; });
  auto low = above;  // the next one below is low - 1
  auto high = above;
  float nearest = std::numeric_limits<float>::infinity();
  while (low != treads_.begin() || high != treads_.end()) {
    const float below_gap =
        low != treads_.begin() ? p.z() - (low - 1)->z : std::numeric_limits<float>::infinity();
    const float above_gap =
        high != treads_.end() ? high->z - p.z() : std::numeric_limits<float>::infinity();
    const bool take_below = below_gap <= above_gap;
    const float gap = take_below ? below_gap : above_gap;
    if (gap >= nearest) break;
    const TreadSurface& tread = take_below ? *(--low) : *(high++);
    if (p.x() >= tread.x_low - margin && p.x() <= tread.x_high + margin) nearest = gap;
  }
  return nearest / std::max(std::abs(ray.z()), kMinIncidence);
}

float StairSurfaceFilter::riserDistance(const Eigen::Vector3f& p,
                                        const Eigen::Vector3f& ray) const {
  // Risers whose height range (with the margin) holds the point: one or two.
  const auto margin = static_cast<float>(params_.extent_margin);
  auto riser = std::lower_bound(risers_.begin(), risers_.end(), p.z() - margin,
                                [](const RiserSurface& r, float z) { return r.z_high < z; });
  float nearest = std::numeric_limits<float>::infinity();
  const auto face = static_cast<float>(params_.nosing_face_height);
  for (; riser != risers_.end() && riser->z_low - margin <= p.z(); ++riser) {
    const float along = riser->normal.dot(p);
    float distance = std::abs(along + riser->offset);
    if (riser->has_nosing_face && p.z() >= riser->z_high - face && p.z() <= riser->z_high) {
      distance = std::min(distance, std::abs(along + riser->nosing_offset));
    }
    const float incidence = std::max(std::abs(riser->normal.dot(ray)), kMinIncidence);
    nearest = std::min(nearest, distance / incidence);
  }
  return nearest;
}

int StairSurfaceFilter::classify(const Eigen::Vector3f& camera_point, SurfaceClass labelled,
                                 const Eigen::Matrix<float, 3, 4>& stair_from_camera) const {
  // Depth noise moves a point along its ray: distances are how far along it the point would
  // have to move to reach a surface (a tread seen at a grazing angle is far along the ray from a
  // riser point just below its edge, though near in height).
  const Eigen::Vector3f from_camera = stair_from_camera.leftCols<3>() * camera_point;
  const Eigen::Vector3f p = from_camera + stair_from_camera.col(3);
  const Eigen::Vector3f ray = from_camera.normalized();
  const float depth_sq = camera_point.z() * camera_point.z();
  const auto tolerance =
      static_cast<float>(params_.plane_distance + params_.plane_distance_per_m2 * depth_sq);
  const auto margin = static_cast<float>(params_.relabel_margin_per_m2 * depth_sq);
  // The mask's label stands unless the other surface is clearly nearer: near an edge depth
  // noise puts a point close to both, and there the mask knows better. Within the margin of its
  // own surface nothing can be clearly nearer.
  const float own_distance = labelled == kTread ? treadDistance(p, ray) : riserDistance(p, ray);
  if (own_distance <= margin) return labelled;
  // Only where a surface of its own class is there to compare with: a riser the estimate does
  // not hold (above the top step) is not the tread in front of it.
  const SurfaceClass other = labelled == kRiser ? kTread : kRiser;
  const float other_distance = other == kTread ? treadDistance(p, ray) : riserDistance(p, ray);
  if (std::isfinite(own_distance) && other_distance + margin < own_distance &&
      other_distance <= tolerance) {
    return other;
  }
  return own_distance <= tolerance ? labelled : -1;
}

void StairSurfaceFilter::keep(const SurfaceClouds& from, int from_class, std::size_t index,
                              int to_class, SurfaceClouds& to) const {
  const bool from_riser = from_class == kRiser;
  const bool to_riser = to_class == kRiser;
  SurfacePoint point = (from_riser ? from.riser : from.tread).points[index];
  if (from.colored_by_class && from_riser != to_riser) {
    const ClassColor color = to_riser ? kRiserColor : kTreadColor;
    point.r = color.r;
    point.g = color.g;
    point.b = color.b;
  }
  (to_riser ? to.riser : to.tread).points.push_back(point);
  const std::vector<cv::Point>& pixels = from_riser ? from.riser_pixels : from.tread_pixels;
  if (index < pixels.size())
    (to_riser ? to.riser_pixels : to.tread_pixels).push_back(pixels[index]);
}

}  // namespace stairnet
