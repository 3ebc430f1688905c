#include "stairnet/geometry/stair_surface_filter.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "stairnet/class_mask.hpp"

namespace stairnet {
namespace {

double finiteOr(double value, double fallback) { return std::isfinite(value) ? value : fallback; }

void finish(SurfaceCloud& cloud) {
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  cloud.is_dense = true;
}

}  // namespace

StairSurfaceFilter::StairSurfaceFilter(StairSurfaceFilterParams params) : params_(params) {}

bool StairSurfaceFilter::apply(const StairEstimate& estimate,
                               const Eigen::Isometry3d& estimate_from_camera,
                               SurfaceClouds& clouds) {
  if (!estimate.detected || estimate.steps.empty()) return false;
  const Eigen::Isometry3d stair_from_estimate = estimate.stair_pose.inverse();
  steps_.clear();
  for (const StairStepEstimate& step : estimate.steps) {
    StepSurfaces surfaces;
    surfaces.tread_z = step.height;
    surfaces.tread_x_low = step.nosing_x;
    surfaces.tread_x_high =
        step.nosing_x + finiteOr(step.run, finiteOr(step.visible_depth, params_.unknown_depth));
    // Without a fitted riser, the riser is the vertical plane through the nosing.
    surfaces.riser = step.has_riser ? step.riser_plane.transformed(stair_from_estimate)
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
    surfaces.riser_z_low = step.height - rise;
    surfaces.riser_z_high = step.height;
    steps_.push_back(surfaces);
  }

  const Eigen::Isometry3d stair_from_camera = stair_from_estimate * estimate_from_camera;
  filtered_.clear();
  filtered_.colored_by_class = clouds.colored_by_class;
  for (const SurfaceClass from : {kRiser, kTread}) {
    const SurfaceCloud& cloud = from == kRiser ? clouds.riser : clouds.tread;
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      const SurfacePoint& point = cloud.points[i];
      const int to = classify(Eigen::Vector3d(point.x, point.y, point.z), from, stair_from_camera);
      if (to >= 0) keep(clouds, from, i, to, filtered_);
    }
  }
  // A stair on which most points do not lie is a wrong fit, not a description of the masks.
  const std::size_t points_in = clouds.riser.size() + clouds.tread.size();
  const std::size_t points_kept = filtered_.riser.size() + filtered_.tread.size();
  if (static_cast<double>(points_kept) <
      params_.min_kept_fraction * static_cast<double>(points_in)) {
    return false;
  }
  finish(filtered_.riser);
  finish(filtered_.tread);
  std::swap(clouds, filtered_);  // the old buffers become next frame's scratch
  return true;
}

double StairSurfaceFilter::distanceTo(SurfaceClass surface, const Eigen::Vector3d& p) const {
  const double margin = params_.extent_margin;
  double nearest = std::numeric_limits<double>::infinity();
  for (const StepSurfaces& step : steps_) {
    if (surface == kTread && p.x() >= step.tread_x_low - margin &&
        p.x() <= step.tread_x_high + margin) {
      nearest = std::min(nearest, std::abs(p.z() - step.tread_z));
    }
    if (surface == kRiser && p.z() >= step.riser_z_low - margin &&
        p.z() <= step.riser_z_high + margin) {
      nearest = std::min(nearest, std::abs(step.riser.signedDistance(p)));
    }
  }
  return nearest;
}

int StairSurfaceFilter::classify(const Eigen::Vector3d& camera_point, SurfaceClass labelled,
                                 const Eigen::Isometry3d& stair_from_camera) const {
  const Eigen::Vector3d p = stair_from_camera * camera_point;
  const double depth = camera_point.z();
  const double tolerance = params_.plane_distance + params_.plane_distance_per_m2 * depth * depth;
  const SurfaceClass other = labelled == kRiser ? kTread : kRiser;
  const double own_distance = distanceTo(labelled, p);
  const double other_distance = distanceTo(other, p);
  // The mask's label stands unless the other surface is clearly nearer: near an edge depth
  // noise puts a point close to both, and there the mask knows better.
  // Only where a surface of its own class is there to compare with: a riser the estimate does
  // not hold (above the top step) is not the tread in front of it.
  const double margin = params_.relabel_margin_per_m2 * depth * depth;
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
