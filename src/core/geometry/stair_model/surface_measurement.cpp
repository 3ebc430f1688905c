#include "surface_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "stairnet/geometry/depth_tolerance.hpp"
#include "stairnet/geometry/robust_statistics.hpp"

namespace stairnet {
namespace stair_passes {
namespace {

// Points within this of a lateral edge (metres) decide whether the image border cut it.
constexpr double kLateralBorderBand = 0.05;
// A tread must lie at least this far below the camera to be seen from above (metres).
constexpr double kMinTreadBelowCamera = 0.03;
// A riser whose normal turns farther than this from the climbing axis is no riser of the
// flight (degrees).
constexpr double kMaxRiserYawDeg = 30.0;

// An edge is the image border when more than a quarter of the points near it touch the border.
// Lateral edges use a wider band and a lower share: the side borders cut a tread along a line
// that perspective slants in the stair frame, so only the band's far corner touches them.
bool atBorder(const std::vector<float>& values, const std::vector<std::uint8_t>& on_border,
              const Edge& edge, bool lower, double min_reach = 0.01, int share_divisor = 4) {
  const double reach = std::max(min_reach, 3.0 * edge.stddev);
  int near = 0, border = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (lower ? v > edge.value + reach : v < edge.value - reach) continue;
    ++near;
    border += on_border[i];
  }
  return near > 0 && border * share_divisor > near;
}

// Pixel quantization: one pixel row at an edge spans distance / (f sin(grazing angle)) on the
// plane; a mask edge is known to a uniform error over that footprint.
void addFootprint(const FrameGeometry& frame, double focal, const Axes& axes, const Surface& s,
                  const Eigen::Vector3d& centroid, bool along_edge, Edge& edge) {
  if (!edge.valid) return;
  Eigen::Vector3d point;
  if (s.surface == kTread) {
    point = along_edge ? axes.fromFrame(edge.value, centroid.y(), centroid.z())
                       : axes.fromFrame(centroid.x(), edge.value, centroid.z());
  } else {
    point = along_edge ? axes.fromFrame(centroid.x(), centroid.y(), edge.value)
                       : axes.fromFrame(centroid.x(), edge.value, centroid.z());
  }
  const Eigen::Vector3d sight = point - frame.camera_centre;
  const double distance = sight.norm();
  const double sine = std::max(0.05, std::abs(s.fit.plane.normal.dot(sight)) / distance);
  const double footprint = distance / (focal * sine);
  edge.stddev = std::hypot(edge.stddev, footprint / std::sqrt(12.0));
}

NormalPrior priorFor(const StairModelParams& params, const FrameGeometry& frame,
                     SurfaceClass surface) {
  NormalPrior prior;
  prior.direction = frame.up;
  prior.constrained = params.constrain_normals;
  prior.kind = surface == kTread ? NormalPrior::Kind::kParallel : NormalPrior::Kind::kPerpendicular;
  prior.max_angle_rad =
      (surface == kTread ? params.max_tread_tilt_deg : params.max_riser_tilt_deg) * kDegree;
  return prior;
}

}  // namespace

void reproject(const FrameGeometry& frame, const SurfacePoints& points, const int* indices,
               int count, const Plane& plane, const Axes& axes, SurfaceClass surface,
               int max_points, bool with_depth_check, Reprojection& out) {
  const Eigen::Vector3d& camera_centre = frame.camera_centre;
  const cv::Size& image_size = frame.image_size;
  // The sensor often leaves the outermost columns without depth: a few pixels of margin.
  const int margin = std::max(4, 2 * frame.stride);
  const int step = std::max(1, (count + max_points - 1) / max_points);
  // Written through raw pointers into buffers sized for every visited point, then trimmed to
  // the kept ones (push_back's capacity checks cost about as much as the projection).
  const auto room = static_cast<std::size_t>(count > 0 ? (count + step - 1) / step : 0);
  out.along.resize(room);
  out.lateral.resize(room);
  out.on_border.resize(room);
  out.on_plane.resize(with_depth_check ? room : 0);
  float* along = out.along.data();
  float* lateral = out.lateral.data();
  std::uint8_t* on_border = out.on_border.data();
  std::uint8_t* on_plane = out.on_plane.data();
  // In float, relative to the camera: q = t * ray with t = -(n.c + d) / (n.ray).
  const Eigen::Vector3f normal = plane.normal.cast<float>();
  const auto numerator = static_cast<float>(-(plane.normal.dot(camera_centre) + plane.offset));
  const Eigen::Vector3f along_axis = (surface == kTread ? axes.x : axes.z).cast<float>();
  const Eigen::Vector3f lateral_axis = axes.y.cast<float>();
  const auto along_origin = static_cast<float>(along_axis.cast<double>().dot(camera_centre));
  const auto lateral_origin = static_cast<float>(axes.y.dot(camera_centre));
  std::size_t kept = 0;
  for (int i = 0; i < count; i += step) {
    const auto index = static_cast<std::size_t>(indices[i]);
    const Eigen::Vector3f ray = points.ray(index);
    const float t = numerator / normal.dot(ray);
    if (!(t > 0.0f) || !std::isfinite(t)) continue;
    along[kept] = along_origin + t * along_axis.dot(ray);
    lateral[kept] = lateral_origin + t * lateral_axis.dot(ray);
    const cv::Point& pixel = points.pixels[index];
    on_border[kept] = pixel.x < margin || pixel.y < margin ||
                      pixel.x >= image_size.width - margin || pixel.y >= image_size.height - margin;
    if (with_depth_check) {
      // |t - 1| |ray| <= tolerance(|ray|), squared (no root per point).
      const float range2 = ray.squaredNorm();
      const auto tolerance = static_cast<float>(planeTolerance(range2));
      on_plane[kept] = (t - 1.0f) * (t - 1.0f) * range2 <= tolerance * tolerance;
    }
    ++kept;
  }
  out.along.resize(kept);
  out.lateral.resize(kept);
  out.on_border.resize(kept);
  out.on_plane.resize(with_depth_check ? kept : 0);
}

PlaneFitResult orient(PlaneFitResult fit, SurfaceClass surface, const FrameGeometry& frame) {
  const bool flip = surface == kTread ? fit.plane.normal.dot(frame.up) < 0.0
                                      : fit.plane.signedDistance(frame.camera_centre) < 0.0;
  if (flip) fit.plane = fit.plane.flipped();
  return fit;
}

void SurfaceMeasurer::edgesOf(const std::vector<float>& values, Edge& lower, Edge& upper) {
  edge_values_.assign(values.begin(), values.end());
  EdgeEstimate low, high;
  bothEdges(edge_values_, edge_scratch_, low, high);
  const auto to_edge = [](const EdgeEstimate& e) {
    Edge edge;
    edge.valid = e.valid;
    edge.value = e.edge;
    // The samples' spacing near the edge over the square root of how many pinned it down.
    edge.stddev = e.band_count > 0 ? e.band / e.band_count * std::sqrt(e.band_count) : 0.0;
    return edge;
  };
  lower = to_edge(low);
  upper = to_edge(high);
}

// The front and back (bottom and top) edges again from lateral strips (StripEdgeEstimator);
// false when the surface is too narrow or sparse for that.
bool SurfaceMeasurer::refineAlongEdges(Surface& s) {
  if (!s.low_edge.valid || !s.high_edge.valid || !s.right_edge.valid || !s.left_edge.valid) {
    return false;
  }
  StripPointsView view;
  view.along = &reprojection_.along;
  view.lateral = &reprojection_.lateral;
  view.on_border = &reprojection_.on_border;
  view.on_plane = &reprojection_.on_plane;
  AxisEdge lower{s.low_edge.value, s.low_edge.stddev, false};
  AxisEdge upper{s.high_edge.value, s.high_edge.stddev, false};
  if (!strip_edges_.refine(view, s.right_edge.value, s.left_edge.value, lower, upper)) {
    return false;
  }
  s.low_edge.value = lower.value;
  s.low_edge.at_border = lower.at_border;
  s.high_edge.value = upper.value;
  s.high_edge.at_border = upper.at_border;
  return true;
}

Surface SurfaceMeasurer::measureOne(const FrameGeometry& frame, double focal,
                                    const SurfacePoints& points, const int* indices, int count,
                                    const PlaneFitResult& fit, SurfaceClass surface,
                                    const Axes& axes) {
  Surface s;
  s.surface = surface;
  s.fit = orient(fit, surface, frame);
  s.point_count = count;
  const Eigen::Vector3d centroid = axes.toFrame(s.fit.centroid);
  s.position = surface == kTread ? centroid.z() : centroid.x();
  s.position_stddev = s.fit.offset_stddev;
  s.lateral_centre = centroid.y();
  Reprojection& r = reprojection_;
  reproject(frame, points, indices, count, s.fit.plane, axes, surface, kMaxEdgePoints, true, r);
  if (r.along.size() < 8) return s;
  edgesOf(r.along, s.low_edge, s.high_edge);
  edgesOf(r.lateral, s.right_edge, s.left_edge);
  addFootprint(frame, focal, axes, s, centroid, true, s.low_edge);
  addFootprint(frame, focal, axes, s, centroid, true, s.high_edge);
  addFootprint(frame, focal, axes, s, centroid, false, s.right_edge);
  addFootprint(frame, focal, axes, s, centroid, false, s.left_edge);
  if (!refineAlongEdges(s)) {
    s.low_edge.at_border = atBorder(r.along, r.on_border, s.low_edge, true);
    s.high_edge.at_border = atBorder(r.along, r.on_border, s.high_edge, false);
  }
  s.right_edge.at_border =
      atBorder(r.lateral, r.on_border, s.right_edge, true, kLateralBorderBand, 10);
  s.left_edge.at_border =
      atBorder(r.lateral, r.on_border, s.left_edge, false, kLateralBorderBand, 10);
  return s;
}

void SurfaceMeasurer::measure(const StairModelParams& params, const FrameGeometry& frame,
                              const PinholeIntrinsics& intrinsics, const Axes& axes,
                              const SurfaceLayer& layer,
                              const std::vector<SurfaceFragment>& fragments, SurfaceClass surface,
                              std::vector<Surface>& out) {
  out.clear();
  std::vector<std::pair<double, int>> order;
  for (std::size_t i = 0; i < fragments.size(); ++i) {
    const Eigen::Vector3d c = axes.toFrame(fragments[i].fit.centroid);
    order.emplace_back(surface == kTread ? c.z() : c.x(), static_cast<int>(i));
  }
  std::sort(order.begin(), order.end());
  const double gap = 0.5 * (surface == kTread ? params.min_rise : params.min_run);
  const NormalPrior prior = priorFor(params, frame, surface);
  const double focal = 0.5 * (intrinsics.fx + intrinsics.fy) / frame.stride;
  const SurfacePoints& points = layer.points;
  std::size_t first = 0;
  while (first < order.size()) {
    std::size_t last = first + 1;
    while (last < order.size() && order[last].first - order[last - 1].first < gap) ++last;
    if (last - first == 1) {
      const SurfaceFragment& f = fragments[static_cast<std::size_t>(order[first].second)];
      out.push_back(measureOne(frame, focal, points, layer.segmenter.indicesOf(f), f.count, f.fit,
                               surface, axes));
    } else {
      merged_indices_.clear();
      for (std::size_t k = first; k < last; ++k) {
        const SurfaceFragment& f = fragments[static_cast<std::size_t>(order[k].second)];
        const int* indices = layer.segmenter.indicesOf(f);
        merged_indices_.insert(merged_indices_.end(), indices, indices + f.count);
      }
      const PlaneFitResult fit = fitter_.fit(points.points, merged_indices_, prior);
      if (fit.valid) {
        out.push_back(measureOne(frame, focal, points, merged_indices_.data(),
                                 static_cast<int>(merged_indices_.size()), fit, surface, axes));
      }
    }
    first = last;
  }
}

void dropImplausibleSurfaces(const FrameGeometry& frame, const Axes& axes,
                             MeasuredSurfaces& surfaces) {
  // A tread's top can only be seen from above it: a "tread" at or above the camera's height is
  // a riser or wall the mask took (it would join the flight as a step of the wrong height).
  const double camera_height = axes.toFrame(frame.camera_centre).z();
  std::vector<Surface>& treads = surfaces.treads;
  treads.erase(std::remove_if(treads.begin(), treads.end(),
                              [&](const Surface& tread) {
                                return tread.position > camera_height - kMinTreadBelowCamera;
                              }),
               treads.end());
  // A riser of the flight faces along its climbing axis: a vertical surface facing sideways is
  // a side wall or a stringer the mask took (its height would skew the typical riser's).
  const double min_cosine = std::cos(kMaxRiserYawDeg * kDegree);
  std::vector<Surface>& risers = surfaces.risers;
  risers.erase(std::remove_if(risers.begin(), risers.end(),
                              [&](const Surface& riser) {
                                return std::abs(riser.fit.plane.normal.dot(axes.x)) < min_cosine;
                              }),
               risers.end());
}

void summarise(const MeasuredSurfaces& surfaces, std::vector<SurfaceSummary>& out) {
  out.clear();
  for (const auto* list : {&surfaces.treads, &surfaces.risers}) {
    for (const Surface& surface : *list) {
      SurfaceSummary summary;
      summary.surface = surface.surface;
      summary.points = surface.point_count;
      summary.position = surface.position;
      summary.low = surface.low_edge.value;
      summary.high = surface.high_edge.value;
      summary.right = surface.right_edge.value;
      summary.left = surface.left_edge.value;
      summary.low_at_border = surface.low_edge.at_border;
      summary.high_at_border = surface.high_edge.at_border;
      summary.right_at_border = surface.right_edge.at_border;
      summary.left_at_border = surface.left_edge.at_border;
      out.push_back(summary);
    }
  }
}

}  // namespace stair_passes
}  // namespace stairnet
