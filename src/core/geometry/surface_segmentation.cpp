#include "stairnet/geometry/surface_segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "stairnet/geometry/robust_statistics.hpp"

namespace stairnet {
namespace {
constexpr std::size_t kMaxSplitValues = 2048;
}  // namespace

void SurfacePoints::clear() {
  points.clear();
  pixels.clear();
}

void SurfaceSegmenter::segment(const SurfacePoints& points, SurfaceClass surface,
                               cv::Size image_size, int stride, const Eigen::Vector3d& up,
                               const SegmentationParams& params,
                               std::vector<SurfaceFragment>& fragments,
                               const Eigen::Vector3d* split_axis,
                               const std::vector<ImageLine>* split_lines) {
  fragments.clear();
  labelComponents(points, image_size, stride, params.max_gap, params.bridge_depth_step);
  if (static_cast<int>(points.size()) < std::max(params.min_points, 3)) return;
  resplit(points, surface, up, params, split_axis, fragments, split_lines);
}

bool SurfaceSegmenter::dominantNormal(const SurfacePoints& points, SurfaceClass surface,
                                      const Eigen::Vector3d& up, const SegmentationParams& params,
                                      int max_components, Eigen::Vector3d& normal) {
  // The largest components, biggest first.
  std::vector<std::pair<int, std::size_t>> sizes;
  for (std::size_t label = 1; label + 1 < component_start_.size(); ++label) {
    const int count = component_start_[label + 1] - component_start_[label];
    if (count >= params.min_points) sizes.emplace_back(count, label);
  }
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  if (static_cast<int>(sizes.size()) > max_components)
    sizes.resize(static_cast<std::size_t>(max_components));
  NormalPrior prior;
  prior.direction = up;
  prior.max_angle_rad = params.max_tilt_rad;
  prior.constrained = params.constrain_normals;
  prior.kind = surface == kTread ? NormalPrior::Kind::kParallel : NormalPrior::Kind::kPerpendicular;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  component_fits_.clear();
  for (const auto& [count, label] : sizes) {
    const int begin = component_start_[label];
    const PlaneFitResult fit =
        fitter_.fit(points.points, order_.data() + begin, static_cast<std::size_t>(count), prior);
    component_fits_.push_back({begin, count, prior, fit});
    if (!fit.valid) continue;
    Eigen::Vector3d n = fit.plane.normal - fit.plane.normal.dot(up) * up;
    if (n.norm() < 1e-6) continue;
    n.normalize();
    if (n.dot(sum) < 0.0) n = -n;
    // Inverse-variance weights: a single riser's normal is sharp; a component of several risers
    // (a row of them above the camera, merged in the image) fits a slanted plane through their
    // edges, with a large normal uncertainty, and must not outvote it.
    const double ratio = static_cast<double>(fit.inlier_count) / std::max(1, fit.point_count);
    const double stddev = std::max(fit.normal_stddev, 1e-4);
    sum += ratio / (stddev * stddev) * n;
  }
  if (sum.norm() < 1e-9) return false;
  normal = sum.normalized();
  return true;
}

void SurfaceSegmenter::resplit(const SurfacePoints& points, SurfaceClass surface,
                               const Eigen::Vector3d& up, const SegmentationParams& params,
                               const Eigen::Vector3d* split_axis,
                               std::vector<SurfaceFragment>& fragments,
                               const std::vector<ImageLine>* split_lines) {
  fragments.clear();
  split_lines_ = split_lines != nullptr && !split_lines->empty() ? split_lines : nullptr;
  // Splitting only reorders points inside their component, so the components stay contiguous.
  for (std::size_t label = 1; label + 1 < component_start_.size(); ++label) {
    const int begin = component_start_[label];
    const int count = component_start_[label + 1] - begin;
    if (count < params.min_points) continue;
    splitAndFit(points, surface, up, params, split_axis, begin, count, 0, fragments);
  }
  split_lines_ = nullptr;
  component_fits_.clear();  // the splits reordered the components' slices
}

PlaneFitResult SurfaceSegmenter::fitSlice(const SurfacePoints& points, int begin, int count,
                                          const NormalPrior& prior) {
  for (const SliceFit& cached : component_fits_) {
    if (cached.begin == begin && cached.count == count && cached.prior.kind == prior.kind &&
        cached.prior.direction == prior.direction &&
        cached.prior.max_angle_rad == prior.max_angle_rad &&
        cached.prior.constrained == prior.constrained) {
      return cached.fit;
    }
  }
  return fitter_.fit(points.points, order_.data() + begin, static_cast<std::size_t>(count), prior);
}

int SurfaceSegmenter::chooseSplitLine(const SurfacePoints& points, const int* indices, int count,
                                      const Eigen::Vector3f& axis,
                                      const SegmentationParams& params) {
  if (split_lines_ == nullptr) return -1;
  const auto size = static_cast<std::size_t>(count);
  const std::size_t step = std::max<std::size_t>(1, (size + kMaxSplitValues - 1) / kMaxSplitValues);
  // Each side needs min_points of all the points, so of the thinned ones min_points / step.
  const std::size_t min_side = std::max<std::size_t>(3, params.min_points / step);
  int best = -1;
  std::size_t best_smaller = 0;
  for (std::size_t l = 0; l < split_lines_->size(); ++l) {
    const ImageLine& line = (*split_lines_)[l];
    side_coordinates_[0].clear();
    side_coordinates_[1].clear();
    for (std::size_t i = 0; i < size; i += step) {
      const auto index = static_cast<std::size_t>(indices[i]);
      side_coordinates_[line.side(points.pixels[index]) < 0.0f ? 0 : 1].push_back(
          axis.dot(points.points[index]));
    }
    const std::size_t smaller = std::min(side_coordinates_[0].size(), side_coordinates_[1].size());
    if (smaller < min_side || smaller <= best_smaller) continue;
    const double separation =
        std::abs(quantile(side_coordinates_[0], 0.5) - quantile(side_coordinates_[1], 0.5));
    if (separation < params.min_separation) continue;
    best = static_cast<int>(l);
    best_smaller = smaller;
  }
  return best;
}

void SurfaceSegmenter::splitAndFit(const SurfacePoints& points, SurfaceClass surface,
                                   const Eigen::Vector3d& up, const SegmentationParams& params,
                                   const Eigen::Vector3d* split_axis, int begin, int count,
                                   int depth, std::vector<SurfaceFragment>& fragments) {
  if (count < params.min_points) return;
  int* indices = order_.data() + begin;
  const auto size = static_cast<std::size_t>(count);

  NormalPrior prior;
  prior.direction = up;
  prior.max_angle_rad = params.max_tilt_rad;
  prior.kind = surface == kTread ? NormalPrior::Kind::kParallel : NormalPrior::Kind::kPerpendicular;
  prior.constrained = params.constrain_normals;

  // Treads stack along up. Risers stack along their own horizontal normal, which the dominant
  // riser of a merged component gives.
  PlaneFitResult riser_fit;
  bool riser_fitted = false;
  Eigen::Vector3d axis = up;
  if (surface == kRiser && split_axis != nullptr) {
    axis = *split_axis;
  } else if (surface == kRiser) {
    riser_fitted = true;
    riser_fit = depth == 0 ? fitSlice(points, begin, count, prior)
                           : fitter_.fit(points.points, indices, size, prior);
    Eigen::Vector3d normal = riser_fit.valid ? riser_fit.plane.normal : Eigen::Vector3d::Zero();
    if (!riser_fit.valid) {
      for (std::size_t i = 0; i < size; ++i) normal += points.ray(indices[i]).cast<double>();
    }
    axis = normal - normal.dot(up) * up;
    if (axis.norm() < 1e-6) return;
    axis.normalize();
  }

  // The split is decided on an even thinning (a few thousand values place a threshold in a
  // gap as well as all of them); the partition below moves every point.
  const std::size_t step = std::max<std::size_t>(1, (size + kMaxSplitValues - 1) / kMaxSplitValues);
  coordinates_.clear();
  const Eigen::Vector3f axis_f = axis.cast<float>();
  for (std::size_t i = 0; i < size; i += step) {
    coordinates_.push_back(axis_f.dot(points.points[indices[i]]));
  }
  const TwoClassSplit split =
      otsuSplit(coordinates_, params.histogram_bin, params.min_separation, histogram_);
  const bool can_split =
      depth < params.max_depth && split.valid && split.separation() >= params.min_separation;
  // Moves the points where in_first_part(index) holds to the front and splits both parts.
  const auto split_by = [&](auto in_first_part) {
    int* middle = std::partition(indices, indices + count, in_first_part);
    const int low_count = static_cast<int>(middle - indices);
    splitAndFit(points, surface, up, params, split_axis, begin, low_count, depth + 1, fragments);
    splitAndFit(points, surface, up, params, split_axis, begin + low_count, count - low_count,
                depth + 1, fragments);
  };
  const auto split_here = [&]() {
    const auto threshold = static_cast<float>(split.threshold);
    split_by([&](int index) {
      return axis_f.dot(points.points[static_cast<std::size_t>(index)]) < threshold;
    });
  };
  if (can_split && (split.valley_ratio <= params.max_valley_ratio ||
                    split.bimodality() >= params.min_bimodality)) {
    split_here();
    return;
  }
  // No clear gap in depth: a nosing line through the fragment may still part two surfaces.
  if (depth < params.max_depth) {
    const int line = chooseSplitLine(points, indices, count, axis_f, params);
    if (line >= 0) {
      const ImageLine& cut = (*split_lines_)[static_cast<std::size_t>(line)];
      split_by([&](int index) {
        return cut.side(points.pixels[static_cast<std::size_t>(index)]) < 0.0f;
      });
      return;
    }
  }

  SurfaceFragment fragment;
  fragment.surface = surface;
  fragment.begin = begin;
  fragment.count = count;
  fragment.fit = riser_fitted ? riser_fit
                 : depth == 0 ? fitSlice(points, begin, count, prior)
                              : fitter_.fit(points.points, indices, size, prior);
  // A plane that explains too few of the points, or whose residuals are larger than depth
  // noise explains at its distance, is several surfaces whose clusters the noise blurred
  // together (distant treads of a descending flight) or that Otsu's single cut could not
  // separate (a row of risers above the camera): split anyway. Pieces of one surface cut apart
  // here are merged again by position later.
  const double distance_sq =
      fragment.fit.valid ? (fragment.fit.centroid - params.camera_centre).squaredNorm() : 0.0;
  const bool too_rough = fragment.fit.valid &&
                         fragment.fit.residual_rms >
                             params.max_residual_rms + params.max_residual_rms_per_m2 * distance_sq;
  if (can_split &&
      (!fragment.fit.valid || fragment.inlierRatio() < params.min_single_ratio || too_rough)) {
    split_here();
    return;
  }
  if (!fragment.fit.valid || fragment.inlierRatio() < params.min_inlier_ratio) return;
  if (too_rough) {
    return;
  }
  Eigen::Vector3d view = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < size; i += 16) view += points.ray(indices[i]).cast<double>();
  if (!fragment.fit.plausible(prior, view.normalized())) return;
  fragments.push_back(fragment);
}

}  // namespace stairnet
