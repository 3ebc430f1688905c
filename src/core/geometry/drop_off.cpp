#include "stairnet/geometry/drop_off.hpp"
#include "stairnet/geometry/robust_statistics.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "stairnet/geometry/depth_chords.hpp"

namespace stairnet {
namespace {

constexpr double kBinSize = 0.01;     // metres, the floor's height histogram
constexpr int kLipRows = 12;          // rows a floor's end may dip slightly before its drop
constexpr int kLevelRows = 3;         // rows to a second sample of a surface past the edge
constexpr float kMinFloorRun = 0.1f;  // metres of floor a column must show
// The floor's end is measured where the last kDenseSamples floor samples lie within kDenseRows
// rows: a dark floor keeps only specks of depth, and its last speck is no edge.
constexpr int kDenseSamples = 8;
constexpr int kDenseRows = 16;
constexpr int kHalfBand = 2;
constexpr double kStartShare = 0.9;  // the robot's floor starts in the image's bottom tenth // a
                                     // column sample: the mean depth of 2 kHalfBand + 1 pixels

// Noise of one depth sample's height at range z (the sensor's sigma grows with z^2).
double heightTolerance(double base, double z) { return base + 0.003 * z * z; }

enum class FloorEnd { kNone, kBlocked, kDrop, kNoDepth };

// How one image column's floor ends (scanned up from the image's bottom).
struct ColumnEnd {
  FloorEnd kind = FloorEnd::kNone;
  int floor_row = -1;  // the floor's last pixel
  int start_row = -1;  // and its first
  Eigen::Vector3f floor_point = Eigen::Vector3f::Zero();
  int gap = 0;                          // rows without depth after it
  double below_height = kNotEstimated;  // the level surface seen past a drop, below the floor
  bool dense = false;                   // the floor's depth is dense up to its end
};

template <typename DepthT>
ColumnEnd scanColumn(const DepthSampler<DepthT>& sampler, const DropOffParams& params,
                     const Eigen::Vector3f& up, double floor_height, int col) {
  ColumnEnd end;
  int first_off = -1;  // the first row off the floor after its last pixel
  Eigen::Vector3f p, run_start = Eigen::Vector3f::Zero();
  std::array<int, kDenseSamples> recent_rows{};
  int floor_samples = 0;
  const auto height = [&](const Eigen::Vector3f& q) { return static_cast<double>(up.dot(q)); };
  // The floor recedes: a wall crossing the floor's height matches it in a few rows too.
  const auto level = [&]() {
    const Eigen::Vector3f run = end.floor_point - run_start;
    const float rise = std::abs(up.dot(run));
    const float across = (run - up.dot(run) * up).norm();
    return across >= kMinFloorRun && across >= 3.0f * rise;
  };
  for (int row = sampler.depth.rows - 1; row >= 0; --row) {
    if (!sampler.point(col, row, p, kHalfBand)) continue;
    const double h = height(p), tolerance = heightTolerance(params.floor_tolerance, p.z());
    if (std::abs(h - floor_height) <= tolerance) {
      if (end.floor_row < 0) {
        run_start = p;
        end.start_row = row;
        floor_samples = 0;
      }
      recent_rows[floor_samples++ % kDenseSamples] = row;
      end.dense = floor_samples >= kDenseSamples &&
                  recent_rows[floor_samples % kDenseSamples] - row < kDenseRows;
      end.floor_row = row;
      end.floor_point = p;
      first_off = -1;
      continue;
    }
    if (end.floor_row < 0) continue;  // below the floor in the image: the robot's own legs
    if (!level()) {
      end.floor_row = -1;
      continue;
    }
    if (first_off < 0) first_off = row;
    end.gap = end.floor_row - first_off - 1;
    if (h < floor_height - std::max(params.min_drop, tolerance)) {
      end.kind = FloorEnd::kDrop;
      Eigen::Vector3f next;
      if (row >= kLevelRows && sampler.point(col, row - kLevelRows, next, kHalfBand) &&
          std::abs(height(next) - h) <= heightTolerance(params.floor_tolerance, next.z())) {
        end.below_height = floor_height - h;
      }
      return end;
    }
    if (end.gap >= params.min_gap_rows &&
        p.norm() >= params.farther_ratio * end.floor_point.norm()) {
      end.kind = FloorEnd::kNoDepth;  // past a gap only a surface far beyond: nothing near
      return end;
    }
    // Slightly below the floor close to its end: a nosing's lip or a flying pixel; look on.
    if (h < floor_height && end.floor_row - row <= kLipRows) continue;
    end.kind = FloorEnd::kBlocked;
    return end;
  }
  if (end.floor_row < 0 || !level()) return ColumnEnd();
  end.gap = (first_off < 0 ? end.floor_row : end.floor_row - first_off - 1);
  // Past the image's top with too few rows to tell: the end is out of view.
  end.kind = first_off < 0 && end.gap >= params.min_gap_rows ? FloorEnd::kNoDepth : FloorEnd::kNone;
  return end;
}

// Where the camera's ray through (col, row) meets the floor (camera frame); false at or above
// the horizon.
bool onFloorPlane(const PinholeIntrinsics& intrinsics, const Eigen::Vector3f& up,
                  double floor_height, double col, double row, Eigen::Vector3d& point) {
  const Eigen::Vector3d ray((col - intrinsics.cx) / intrinsics.fx,
                            (row - intrinsics.cy) / intrinsics.fy, 1.0);
  const double along = up.cast<double>().dot(ray);
  if (!(along < -1e-6)) return false;
  point = ray * (floor_height / along);
  return true;
}

}  // namespace

template <typename DepthT>
bool DropOffDetector::detectTyped(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
                                  const Eigen::Isometry3d& target_from_camera,
                                  const Eigen::Vector3d& up, DropOff& drop_off) {
  const DepthSampler<DepthT> sampler(depth, intrinsics);
  const Eigen::Vector3f up_camera = (target_from_camera.linear().transpose() * up).cast<float>();
  const int grid = std::max(params_.grid, 1);
  // The floor under the robot: the most common height at the bottom of the image (horizontal
  // surfaces pile up in one bin, walls and objects spread).
  heights_.clear();
  const int first_floor_row =
      static_cast<int>((1.0 - params_.floor_rows_share) * static_cast<double>(depth.rows));
  Eigen::Vector3f point;
  for (int row = std::max(first_floor_row, 0); row < depth.rows; row += grid) {
    for (int col = 1; col + 1 < depth.cols; col += grid) {
      if (sampler.point(col, row, point)) heights_.push_back(up_camera.dot(point));
    }
  }
  if (static_cast<int>(heights_.size()) < params_.min_floor_samples) {
    failure_ = "too little depth at the image's bottom";
    return false;
  }
  std::sort(heights_.begin(), heights_.end());
  std::size_t best = 0, best_count = 0;
  for (std::size_t i = 0, j = 0; i < heights_.size(); ++i) {
    while (j < heights_.size() && heights_[j] - heights_[i] <= 2.0 * kBinSize) ++j;
    if (j - i > best_count) {
      best_count = j - i;
      best = i;
    }
  }
  if (static_cast<int>(best_count) < params_.min_floor_samples) {
    failure_ = "no floor level at the image's bottom";
    return false;
  }
  const double mode = heights_[best] + kBinSize;
  std::vector<double> level;
  for (const double h : heights_) {
    if (std::abs(h - mode) <= params_.floor_tolerance) level.push_back(h);
  }
  const double floor_height = upperMedian(level);  // relative to the camera
  if (!(floor_height < -0.1)) {
    failure_ = "the floor is not below the camera";
    return false;
  }

  // Each column's end of the floor; where it drops, the edge half-way across the pixels the
  // sensor loses at the depth edge beyond the floor's last one.
  edge_points_.clear();
  below_heights_.clear();
  end_columns_.clear();
  const double floor_depth = -floor_height;
  for (int col = 1; col + 1 < depth.cols; col += grid) {
    const ColumnEnd end = scanColumn(sampler, params_, up_camera, floor_height, col);
    if (end.kind == FloorEnd::kNone) continue;
    end_columns_.push_back(col);
    if (end.kind == FloorEnd::kBlocked) continue;
    const double range = end.floor_point.norm();
    if (!end.dense) continue;
    if (end.kind == FloorEnd::kNoDepth &&
        (range > params_.max_no_depth_range || floor_depth / range < params_.min_no_depth_cosine)) {
      continue;
    }
    Eigen::Vector3d edge = end.floor_point.cast<double>();
    const double shift = 0.5 * (std::min(end.gap, 2 * params_.edge_lost_pixels) + 1);
    Eigen::Vector3d at_floor, at_edge;
    if (onFloorPlane(intrinsics, up_camera, floor_height, col, end.floor_row, at_floor) &&
        onFloorPlane(intrinsics, up_camera, floor_height, col, end.floor_row - shift, at_edge)) {
      edge += at_edge - at_floor;
    }
    DropEdgePoint sample;
    sample.point = target_from_camera * edge;
    sample.column = col;
    sample.floor_start_row = end.start_row;
    // Depth noise (3 sigma of a D435-like 0.002 z^2) and half a pixel's footprint on the floor.
    const double footprint = range * range / (intrinsics.fy * floor_depth);
    sample.tolerance = params_.max_edge_residual + 0.006 * range * range + 0.5 * footprint;
    edge_points_.push_back(sample);
    below_heights_.push_back(end.below_height);
  }
  const int columns = static_cast<int>(edge_points_.size());
  if (columns < params_.min_columns) {
    failure_ = "too few columns where the floor drops";
    return false;
  }

  // The straight edge most nearly ahead of the camera.
  const Eigen::Vector3d z = up.normalized();
  const std::vector<DropEdgeLine> lines = fitDropEdgeLines(edge_points_, z, params_.min_columns);
  const Eigen::Vector3d camera = target_from_camera.translation();
  const Eigen::Vector3d camera_flat = camera - z.dot(camera) * z;
  Eigen::Vector3d view = target_from_camera.linear().col(2);
  view -= z.dot(view) * z;
  const double min_facing = std::cos(params_.max_edge_angle_deg * M_PI / 180.0);
  const DropEdgeLine* chosen = nullptr;
  double chosen_facing = -2.0;
  Eigen::Vector3d away = Eigen::Vector3d::Zero();
  for (const DropEdgeLine& line : lines) {
    Eigen::Vector3d towards_drop = z.cross(line.direction);
    if (towards_drop.dot(line.centre - camera_flat) < 0.0) towards_drop = -towards_drop;
    const double facing = towards_drop.dot(view.normalized());
    if (facing >= min_facing && facing > chosen_facing) {
      chosen_facing = facing;
      chosen = &line;
      away = -towards_drop;  // up the flight: towards the robot
    }
  }
  if (!chosen) {
    failure_ = "no straight edge ahead";
    return false;
  }
  // Along the line's columns the floor must end at a drop in most of those where it ends.
  int first_col = depth.cols, last_col = -1;
  for (const int i : chosen->inliers) {
    first_col = std::min(first_col, edge_points_[i].column);
    last_col = std::max(last_col, edge_points_[i].column);
  }
  const auto ends = std::count_if(end_columns_.begin(), end_columns_.end(),
                                  [&](int col) { return col >= first_col && col <= last_col; });
  if (static_cast<double>(chosen->inliers.size()) <
      params_.min_column_share * static_cast<double>(ends)) {
    failure_ = "the floor ends without a drop in too many of the edge's columns";
    return false;
  }

  // The robot stands on its floor: it reaches the image's bottom. A level seen from above that
  // starts higher in the image is a raised surface (a box's or a bed's top) whose edge drops to
  // the floor.
  std::vector<double> start_rows;
  for (const int i : chosen->inliers) start_rows.push_back(edge_points_[i].floor_start_row);
  if (upperMedian(start_rows) < kStartShare * depth.rows) {
    failure_ = "the level does not reach the image's bottom: a raised surface";
    return false;
  }

  // Extent along the edge, at the floor's height.
  double low = 1e9, high = -1e9;
  std::vector<double> below;
  for (const int i : chosen->inliers) {
    const Eigen::Vector3d flat = edge_points_[i].point - z.dot(edge_points_[i].point) * z;
    const double t = (flat - chosen->centre).dot(chosen->direction);
    low = std::min(low, t);
    high = std::max(high, t);
    if (std::isfinite(below_heights_[i])) below.push_back(below_heights_[i]);
  }
  const Eigen::Vector3d floor_level = (z.dot(camera) + floor_height) * z;
  const Eigen::Vector3d y = z.cross(away);
  Eigen::Vector3d a = chosen->centre + low * chosen->direction + floor_level;
  Eigen::Vector3d b = chosen->centre + high * chosen->direction + floor_level;
  if (a.dot(y) > b.dot(y)) std::swap(a, b);
  drop_off.found = true;
  drop_off.edge_start = a;
  drop_off.edge_end = b;
  drop_off.up_flight = away;
  drop_off.columns = static_cast<int>(chosen->inliers.size());
  drop_off.drop_height = below.size() >= 3 ? upperMedian(below) : kNotEstimated;
  failure_ = "";
  return true;
}

bool DropOffDetector::detect(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
                             const Eigen::Isometry3d& target_from_camera, const Eigen::Vector3d& up,
                             DropOff& drop_off) {
  drop_off = DropOff();
  failure_ = "no depth or no up direction";
  if (depth.empty() || !(up.norm() > 0.5)) return false;
  if (depth.type() == CV_16UC1) {
    return detectTyped<std::uint16_t>(depth, intrinsics, target_from_camera, up, drop_off);
  }
  if (depth.type() == CV_32FC1) {
    return detectTyped<float>(depth, intrinsics, target_from_camera, up, drop_off);
  }
  return false;
}

void fillDropOffEstimate(const DropOff& drop_off, const Eigen::Vector3d& up,
                         StairEstimate& estimate) {
  estimate.clearKeepingGravity();
  if (!drop_off.found) return;
  estimate.detected = true;
  estimate.drop_off = true;
  estimate.step_count = 0;
  estimate.direction = StairDirection::kDescending;
  estimate.source = EvidenceSource::kDepth;
  estimate.drop_edge_start = drop_off.edge_start;
  estimate.drop_edge_end = drop_off.edge_end;
  estimate.drop_height = drop_off.drop_height;
  const Eigen::Vector3d centre = 0.5 * (drop_off.edge_start + drop_off.edge_end);
  const Eigen::Vector3d x = drop_off.up_flight, z = up.normalized();
  estimate.stair_pose.linear().col(0) = x;
  estimate.stair_pose.linear().col(1) = z.cross(x);
  estimate.stair_pose.linear().col(2) = z;
  estimate.stair_pose.translation() = centre;
  estimate.distance_to_first_step = std::abs(x.dot(centre));
  estimate.width = (drop_off.edge_end - drop_off.edge_start).norm();
  // An edge alone is weaker evidence than steps: at most 0.5, more with more columns.
  estimate.confidence = 0.5 * std::min(1.0, drop_off.columns / 60.0);
}

bool stairLiesBeforeDropOff(const StairEstimate& estimate, const DropOff& drop_off,
                            const Eigen::Isometry3d& target_from_camera) {
  constexpr double kBeforeEdge = 0.1;
  if (!drop_off.found || estimate.steps.empty()) return false;
  const Eigen::Vector3d camera = target_from_camera.translation();
  const Eigen::Vector3d ahead = -drop_off.up_flight;
  const double edge = (0.5 * (drop_off.edge_start + drop_off.edge_end) - camera).dot(ahead);
  return std::all_of(estimate.steps.begin(), estimate.steps.end(),
                     [&](const StairStepEstimate& step) {
                       return (step.nosingCentre() - camera).dot(ahead) < edge - kBeforeEdge;
                     });
}

}  // namespace stairnet
