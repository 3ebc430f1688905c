#include "stairnet/geometry/surface_segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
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

void SurfaceSegmenter::labelComponents(const SurfacePoints& points, cv::Size /*image_size*/,
                                       int stride, int max_gap, const BridgeDepthCheck& bridge) {
  order_.clear();
  component_start_.clear();
  const int n = static_cast<int>(points.size());
  if (n == 0) return;
  stride = std::max(stride, 1);

  // 8-connected components on the cloud's own pixel grid (so a strided cloud stays connected),
  // across holes of up to max_gap cells: the sensor's depth drops out in speckles, and a
  // surface's valid pixels alone fall apart into crumbs. Union-find over row runs: a surface of
  // thousands of pixels is a few runs per row, so this touches each point once and needs no
  // image-sized buffer. Runs need the points in raster order (the cloud builder's); other
  // orders are sorted first.
  max_gap = std::max(max_gap, 0);
  cell_.resize(static_cast<std::size_t>(n));
  bool raster = true;
  // A power-of-two stride divides by a shift, rounding towards zero like `/` (idivs cost more).
  int shift = 0;
  while (shift < 30 && (2 << shift) <= stride) ++shift;
  const bool by_shift = (1 << shift) == stride;
  const auto divide = [&](int v) {
    return stride == 1 ? v : by_shift ? (v + ((v >> 31) & (stride - 1))) >> shift : v / stride;
  };
  int previous = std::numeric_limits<int>::min();  // the last cell, kept out of memory
  for (int i = 0; i < n; ++i) {
    const cv::Point& pixel = points.pixels[static_cast<std::size_t>(i)];
    const int cell = (divide(pixel.y) << 15) | divide(pixel.x);  // rows, columns < 2^15
    raster = raster && cell >= previous;
    previous = cell_[static_cast<std::size_t>(i)] = cell;
  }
  sorted_.resize(static_cast<std::size_t>(n));
  std::iota(sorted_.begin(), sorted_.end(), 0);
  if (!raster) {
    std::stable_sort(sorted_.begin(), sorted_.end(), [this](int a, int b) {
      return cell_[static_cast<std::size_t>(a)] < cell_[static_cast<std::size_t>(b)];
    });
  }

  // A hole is bridged only where the depth either side agrees (`bridge`): at a step's edge the
  // sensor drops out too, and the surfaces either side lie a tread or a riser apart.
  const bool check_depth = bridge.tolerance > 0.0;
  const auto range_of = [&](int k) {
    return (points.points[static_cast<std::size_t>(sorted_[static_cast<std::size_t>(k)])] -
            points.origin)
        .norm();
  };
  // Median range of sorted_[k - 1, k + 1] clipped to [begin, end).
  const auto local_range = [&](int k, int begin, int end) {
    float values[3];
    int count = 0;
    for (int j = std::max(begin, k - 1); j <= std::min(end - 1, k + 1); ++j) {
      values[count++] = range_of(j);
    }
    std::sort(values, values + count);
    return values[count / 2];
  };
  const auto same_depth = [&](float a, float b) {
    const float r = 0.5f * (a + b);
    return std::abs(a - b) <=
           static_cast<float>(bridge.tolerance + bridge.tolerance_per_m2 * r * r);
  };

  // Runs: maximal stretches of one row whose columns follow each other (in sorted_ order).
  runs_.clear();
  for (int k = 0; k < n;) {
    const int first = cell_[static_cast<std::size_t>(sorted_[static_cast<std::size_t>(k)])];
    int last = first;
    int end = k + 1;
    while (end < n) {
      const int cell = cell_[static_cast<std::size_t>(sorted_[static_cast<std::size_t>(end)])];
      if ((cell >> 15) != (first >> 15) || cell - last > 1 + max_gap) break;
      if (check_depth && cell - last > 1) {
        int row_end = end;
        while (row_end < n && row_end < end + 2 &&
               (cell_[static_cast<std::size_t>(sorted_[static_cast<std::size_t>(row_end)])] >>
                15) == (first >> 15)) {
          ++row_end;
        }
        if (!same_depth(local_range(end - 1, k, end), local_range(end + 1, end, row_end))) break;
      }
      last = cell;
      ++end;
    }
    runs_.push_back({first >> 15, first & 0x7fff, last & 0x7fff, k, end - k});
    k = end;
  }
  const int run_count = static_cast<int>(runs_.size());
  parent_.resize(static_cast<std::size_t>(run_count));
  std::iota(parent_.begin(), parent_.end(), 0);
  int* parent = parent_.data();
  const auto find = [parent](int i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];  // path halving
      i = parent[i];
    }
    return i;
  };
  const auto join = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  // Each run joins the runs of the rows up to max_gap + 1 above whose columns come within
  // max_gap + 1 of it (diagonal neighbours included).
  const int rows = runs_.empty() ? 0 : runs_.back().row + 1;
  row_first_run_.assign(static_cast<std::size_t>(rows) + 1, -1);
  for (int r = run_count - 1; r >= 0; --r) {
    row_first_run_[static_cast<std::size_t>(runs_[static_cast<std::size_t>(r)].row)] = r;
  }
  const int reach = 1 + max_gap;
  for (int r = 0; r < run_count; ++r) {
    const Run& run = runs_[static_cast<std::size_t>(r)];
    for (int row = std::max(0, run.row - reach); row < run.row; ++row) {
      for (int a = row_first_run_[static_cast<std::size_t>(row)];
           a >= 0 && a < run_count && runs_[static_cast<std::size_t>(a)].row == row; ++a) {
        const Run& above = runs_[static_cast<std::size_t>(a)];
        if (above.last_col < run.first_col - reach) continue;
        if (above.first_col > run.last_col + reach) break;
        const bool bridged = run.row - row > 1 || above.last_col < run.first_col - 1 ||
                             above.first_col > run.last_col + 1;
        if (check_depth && bridged) {
          // Compare the two runs near the middle of their overlap.
          const int col =
              (std::max(above.first_col, run.first_col) + std::min(above.last_col, run.last_col)) /
              2;
          const auto nearest = [&](const Run& of) {
            int lo = of.begin, hi = of.begin + of.count - 1;
            while (lo < hi) {
              const int mid = (lo + hi) / 2;
              const int mid_col =
                  cell_[static_cast<std::size_t>(sorted_[static_cast<std::size_t>(mid)])] & 0x7fff;
              if (mid_col < col)
                lo = mid + 1;
              else
                hi = mid;
            }
            return local_range(lo, of.begin, of.begin + of.count);
          };
          if (!same_depth(nearest(above), nearest(run))) continue;
        }
        join(r, a);
      }
    }
  }

  // Compact component ids (1-based, so that component_start_ keeps label 0 empty), counts,
  // and the points grouped by component, in raster order within each.
  component_of_.resize(static_cast<std::size_t>(run_count));
  int label_count = 1;
  for (int r = 0; r < run_count; ++r) {
    const int root = find(r);
    component_of_[static_cast<std::size_t>(r)] =
        root == r ? label_count++ : component_of_[static_cast<std::size_t>(root)];
  }
  component_start_.assign(static_cast<std::size_t>(label_count) + 1, 0);
  for (int r = 0; r < run_count; ++r) {
    component_start_[static_cast<std::size_t>(component_of_[static_cast<std::size_t>(r)]) + 1] +=
        runs_[static_cast<std::size_t>(r)].count;
  }
  for (int label = 0; label < label_count; ++label) {
    component_start_[static_cast<std::size_t>(label) + 1] +=
        component_start_[static_cast<std::size_t>(label)];
  }
  order_.resize(static_cast<std::size_t>(n));
  component_fill_.assign(component_start_.begin(), component_start_.end() - 1);
  for (int r = 0; r < run_count; ++r) {
    const Run& run = runs_[static_cast<std::size_t>(r)];
    int& fill =
        component_fill_[static_cast<std::size_t>(component_of_[static_cast<std::size_t>(r)])];
    std::copy_n(sorted_.begin() + run.begin, run.count, order_.begin() + fill);
    fill += run.count;
  }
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
  for (const auto& [count, label] : sizes) {
    const PlaneFitResult fit = fitter_.fit(points.points, order_.data() + component_start_[label],
                                           static_cast<std::size_t>(count), prior);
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
    riser_fit = fitter_.fit(points.points, indices, size, prior);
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
  fragment.fit = riser_fitted ? riser_fit : fitter_.fit(points.points, indices, size, prior);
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
