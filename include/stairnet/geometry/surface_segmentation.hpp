#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stairnet/class_mask.hpp"
#include "stairnet/geometry/plane_fit.hpp"

namespace stairnet {

// The points of one surface class in the frame the stair is estimated in, with the pixel each
// came from and the camera centre (origin) in that frame.
struct SurfacePoints {
  std::vector<Eigen::Vector3f> points;
  std::vector<cv::Point> pixels;
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();

  std::size_t size() const { return points.size(); }
  // The camera ray of point i (not normalised): depth is measured along the pixel's ray, so
  // the point itself gives the ray's direction, exactly and without storing it.
  Eigen::Vector3f ray(std::size_t i) const { return points[i] - origin; }
  void clear();
};

// A straight line in the depth image (pixel indices, centres at integers): the pixels p with
// normal . (p - point) = 0. A nosing's line separates surfaces of one class that touch in the
// image: risers above the camera (the tread between them is hidden) and the treads of a
// descending flight (the riser between them is hidden).
struct ImageLine {
  Eigen::Vector2f point = Eigen::Vector2f::Zero();
  Eigen::Vector2f normal = Eigen::Vector2f::UnitY();  // unit length
  float side(const cv::Point& pixel) const {
    return normal.x() * (static_cast<float>(pixel.x) - point.x()) +
           normal.y() * (static_cast<float>(pixel.y) - point.y());
  }
};

// One planar piece of a surface class: a tread or a riser of one step (or part of one).
// Its points are order[begin, begin + count) of the segmenter that made it.
struct SurfaceFragment {
  SurfaceClass surface = kTread;
  int begin = 0;
  int count = 0;
  PlaneFitResult fit;
  double inlierRatio() const {
    return fit.point_count > 0 ? static_cast<double>(fit.inlier_count) / fit.point_count : 0.0;
  }
};

// Holes are bridged only between points whose ranges (median of 3 neighbours each side)
// differ by at most tolerance + tolerance_per_m2 * range^2 (metres); tolerance 0 = no check.
struct BridgeDepthCheck {
  double tolerance = 0.0;
  double tolerance_per_m2 = 0.0;
};

struct SegmentationParams {
  // Fragments with fewer points are dropped (already divided by the cloud's stride squared).
  int min_points = 100;
  // Pixels up to this many grid cells apart are connected: depth drops out in speckles (dark
  // or shiny surfaces, distance), and a surface must not fall apart into crumbs. Surfaces that
  // touch through a gap are split again by the height / climbing-axis split below.
  int max_gap = 0;
  BridgeDepthCheck bridge_depth_step;
  // A fragment is split in two along the split axis (treads: up; risers: their horizontal
  // normal) when the two halves' means are at least min_separation apart and the split is
  // clearly two clusters: an almost empty valley between them (histogram smoothed over
  // min_separation; valley density <= max_valley_ratio of the lower peak), or a separation of
  // at least min_bimodality pooled standard deviations.
  double min_separation = 0.025;
  double max_valley_ratio = 0.25;
  double min_bimodality = 4.5;
  double histogram_bin = 0.005;
  int max_depth = 6;
  // Normal constraints: treads within max_tilt_rad of up, risers within max_tilt_rad of
  // horizontal. Fragments whose plane has fewer inliers than min_inlier_ratio are dropped.
  double max_tilt_rad = 0.26;
  double min_inlier_ratio = 0.5;
  // A fragment whose plane holds fewer inliers than this is split even without a clear gap.
  double min_single_ratio = 0.85;
  // (No parameter of its own: a fragment that depth alone does not split is cut along a split
  // line, segment()'s split_lines, when the medians of its two sides along the split axis lie
  // at least min_separation apart and each side has min_points. Depth noise at range blurs the
  // gap between touching surfaces, not their mean positions.)
  // Fit treads exactly horizontal and risers exactly vertical (about `up`); the free fit then
  // only judges plausibility. Off: free fits within max_tilt_rad.
  bool constrain_normals = true;
  // A fragment whose plane residuals exceed max_residual_rms + max_residual_rms_per_m2 * d^2
  // (d: its centroid's distance from camera_centre; depth noise grows with d^2) is a scatter
  // of wild depth values, not a surface: the adaptive inlier threshold would take it all in.
  double max_residual_rms = 0.02;
  double max_residual_rms_per_m2 = 0.01;
  Eigen::Vector3d camera_centre = Eigen::Vector3d::Zero();
  PlaneFitParams plane_fit;
};

// Splits one surface class into planar fragments: 8-connected components of its pixels (on the
// cloud's pixel grid), each split recursively where its points form two clusters along the
// split axis (treads of a descending stair touch in the image along the nosing; risers above
// the camera's height touch where the tread between them is hidden), then a robust plane per
// fragment. Buffers are kept between frames.
class SurfaceSegmenter {
 public:
  // image_size: the depth image; stride: the cloud's pixel stride. Treads split along up;
  // risers along split_axis when given, else along each component's dominant riser normal.
  // split_lines (optional): nosing lines fragments may be cut along (SegmentationParams).
  void segment(const SurfacePoints& points, SurfaceClass surface, cv::Size image_size, int stride,
               const Eigen::Vector3d& up, const SegmentationParams& params,
               std::vector<SurfaceFragment>& fragments, const Eigen::Vector3d* split_axis = nullptr,
               const std::vector<ImageLine>* split_lines = nullptr);
  // The two steps of segment(): label the 8-connected components (bridging holes of up to
  // max_gap grid cells where the depth either side agrees), then split and fit them.
  void labelComponents(const SurfacePoints& points, cv::Size image_size, int stride,
                       int max_gap = 0, const BridgeDepthCheck& bridge = BridgeDepthCheck());
  // The horizontal normal of the largest components' planes (risers: the flight's climbing
  // axis, up to sign), weighted by inliers and inlier ratio; false without a usable component.
  bool dominantNormal(const SurfacePoints& points, SurfaceClass surface, const Eigen::Vector3d& up,
                      const SegmentationParams& params, int max_components,
                      Eigen::Vector3d& normal);
  // Splits the same components again along another axis (risers: once the stair's climbing
  // axis is known, merged risers split cleanly along it).
  void resplit(const SurfacePoints& points, SurfaceClass surface, const Eigen::Vector3d& up,
               const SegmentationParams& params, const Eigen::Vector3d* split_axis,
               std::vector<SurfaceFragment>& fragments,
               const std::vector<ImageLine>* split_lines = nullptr);

  // Point indices of all fragments (each fragment is a slice); valid until the next segment().
  const std::vector<int>& order() const { return order_; }
  // After labelComponents: component c's points are order()[starts[c], starts[c + 1]).
  const std::vector<int>& componentStarts() const { return component_start_; }
  const int* indicesOf(const SurfaceFragment& fragment) const {
    return order_.data() + fragment.begin;
  }

 private:
  // The split line that cuts indices[0, count) into two sides with separated medians along
  // axis (the most even such cut), or -1.
  int chooseSplitLine(const SurfacePoints& points, const int* indices, int count,
                      const Eigen::Vector3f& axis, const SegmentationParams& params);
  void splitAndFit(const SurfacePoints& points, SurfaceClass surface, const Eigen::Vector3d& up,
                   const SegmentationParams& params, const Eigen::Vector3d* split_axis, int begin,
                   int count, int depth, std::vector<SurfaceFragment>& fragments);
  // fitter_'s plane of order_[begin, begin + count) under `prior`; dominantNormal's own fit of
  // that component where it made one (the slice is not reordered before resplit cuts it).
  PlaneFitResult fitSlice(const SurfacePoints& points, int begin, int count,
                          const NormalPrior& prior);

  // A stretch of consecutive grid cells of one row: sorted_[begin, begin + count).
  struct Run {
    int row, first_col, last_col, begin, count;
  };
  std::vector<int> cell_;         // (row << 15) | column per point, on the cloud's grid
  std::vector<int> sorted_;       // point indices in raster order
  std::vector<int> sorted_cell_;  // their cells, where the cloud was not in raster order
  std::vector<Run> runs_;
  std::vector<int> row_first_run_;  // first run of each grid row, -1 = none
  std::vector<int> parent_;         // per run
  std::vector<int> component_of_;   // per run
  std::vector<int> component_start_;
  std::vector<int> component_fill_;
  std::vector<int> order_;
  std::vector<float> coordinates_;
  std::vector<double> histogram_;
  std::vector<float> side_coordinates_[2];
  const std::vector<ImageLine>* split_lines_ = nullptr;  // during segment() / resplit()
  // dominantNormal's fits, until the next resplit() or labelComponents().
  struct SliceFit {
    int begin, count;
    NormalPrior prior;
    PlaneFitResult fit;
  };
  std::vector<SliceFit> component_fits_;
  RobustPlaneFitter fitter_;
};

}  // namespace stairnet
