#include "stairnet/geometry/drop_off.hpp"
#include "stairnet/geometry/robust_statistics.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "stairnet/class_mask.hpp"
#include "stairnet/geometry/depth_chords.hpp"

namespace stairnet {
namespace {

// Noise of one depth sample's height at range z (the sensor's sigma grows with z^2).
double heightTolerance(double base, double z) { return base + 0.003 * z * z; }

}  // namespace

template <typename DepthT>
bool DropOffDetector::detectTyped(const cv::Mat& labels, const cv::Mat& depth,
                                  const PinholeIntrinsics& intrinsics,
                                  const Eigen::Isometry3d& target_from_camera,
                                  const Eigen::Vector3d& up, DropOff& drop_off) {
  const DepthSampler<DepthT> sampler(depth, intrinsics);
  const Eigen::Vector3f up_camera = (target_from_camera.linear().transpose() * up).cast<float>();
  const int grid = std::max(params_.grid, 1);
  // The floor under the robot: tread-like pixels at the bottom of the image.
  heights_.clear();
  const int first_floor_row =
      static_cast<int>((1.0 - params_.floor_rows_share) * static_cast<double>(depth.rows));
  Eigen::Vector3f point;
  for (int row = std::max(first_floor_row, 0); row < depth.rows; row += grid) {
    const std::uint8_t* label_row = labels.ptr<std::uint8_t>(row);
    for (int col = 1; col + 1 < depth.cols; col += grid) {
      if (label_row[col] != kTread || !sampler.point(col, row, point)) continue;
      heights_.push_back(up_camera.dot(point));
    }
  }
  if (static_cast<int>(heights_.size()) < params_.min_floor_samples) return false;
  const double floor_height = upperMedian(heights_);  // relative to the camera
  if (!(floor_height < -0.1)) return false;           // the camera stands above its floor

  const auto onFloor = [&](const Eigen::Vector3f& p) {
    return std::abs(up_camera.dot(p) - floor_height) <=
           heightTolerance(params_.floor_tolerance, p.z());
  };
  edge_points_.clear();
  below_heights_.clear();
  int ends_in_view = 0;
  for (int col = 1; col + 1 < depth.cols; col += grid) {
    int last_floor_row = -1;
    for (int row = depth.rows - 1; row >= 0; row -= grid) {
      if (!sampler.point(col, row, point)) continue;
      if (onFloor(point)) {
        last_floor_row = row;
        continue;
      }
      if (last_floor_row < 0) continue;  // below the floor in the image: the robot's own legs
      const double height = up_camera.dot(point);
      const double drop =
          std::max(params_.min_drop, heightTolerance(params_.floor_tolerance, point.z()));
      ++ends_in_view;
      if (height < floor_height - drop) {
        // The floor's last pixel, searched row by row between the two samples.
        Eigen::Vector3f edge, candidate;
        bool have_edge = sampler.point(col, last_floor_row, edge);
        for (int r = last_floor_row - 1; r > row; --r) {
          if (sampler.point(col, r, candidate) && onFloor(candidate)) {
            edge = candidate;
            have_edge = true;
          }
        }
        if (have_edge) {
          edge_points_.push_back(target_from_camera * edge.cast<double>());
          if (labels.ptr<std::uint8_t>(row)[col] == kTread) {
            below_heights_.push_back(floor_height - height);
          }
        }
      }
      break;
    }
  }
  const int columns = static_cast<int>(edge_points_.size());
  if (columns < params_.min_columns ||
      columns < params_.min_column_share * static_cast<double>(ends_in_view)) {
    return false;
  }

  // A straight edge: the horizontal line through the edge points (principal axis), refitted
  // without the points far off it.
  const Eigen::Vector3d z = up.normalized();
  const auto horizontal = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(p - z.dot(p) * z);
  };
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::Zero();
  std::vector<double> residuals;
  std::vector<std::uint8_t> kept(edge_points_.size(), 1);
  for (int pass = 0; pass < 2; ++pass) {
    centre.setZero();
    int count = 0;
    for (std::size_t i = 0; i < edge_points_.size(); ++i) {
      if (!kept[i]) continue;
      centre += horizontal(edge_points_[i]);
      ++count;
    }
    if (count < params_.min_columns) return false;
    centre /= count;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < edge_points_.size(); ++i) {
      if (!kept[i]) continue;
      const Eigen::Vector3d d = horizontal(edge_points_[i]) - centre;
      scatter += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
    direction = horizontal(solver.eigenvectors().col(2)).normalized();
    residuals.clear();
    for (std::size_t i = 0; i < edge_points_.size(); ++i) {
      const Eigen::Vector3d d = horizontal(edge_points_[i]) - centre;
      const double residual = (d - d.dot(direction) * direction).norm();
      if (kept[i]) residuals.push_back(residual);
      kept[i] = residual <= 0.1;
    }
  }
  if (upperMedian(residuals) > params_.max_edge_residual) return false;

  // Extent along the edge, at the floor's height.
  double low = 1e9, high = -1e9;
  for (std::size_t i = 0; i < edge_points_.size(); ++i) {
    if (!kept[i]) continue;
    const double t = (horizontal(edge_points_[i]) - centre).dot(direction);
    low = std::min(low, t);
    high = std::max(high, t);
  }
  const Eigen::Vector3d camera = target_from_camera.translation();
  const Eigen::Vector3d floor_level = (z.dot(camera) + floor_height) * z;
  Eigen::Vector3d away = z.cross(direction);                      // horizontal, across the edge
  if (away.dot(horizontal(camera) - centre) < 0.0) away = -away;  // towards the robot: up
  const Eigen::Vector3d y = z.cross(away);
  Eigen::Vector3d a = centre + low * direction + floor_level;
  Eigen::Vector3d b = centre + high * direction + floor_level;
  if (a.dot(y) > b.dot(y)) std::swap(a, b);
  drop_off.found = true;
  drop_off.edge_start = a;
  drop_off.edge_end = b;
  drop_off.up_flight = away;
  drop_off.columns = columns;
  drop_off.drop_height = below_heights_.size() >= 3 ? upperMedian(below_heights_) : kNotEstimated;
  return true;
}

bool DropOffDetector::detect(const cv::Mat& labels, const cv::Mat& depth,
                             const PinholeIntrinsics& intrinsics,
                             const Eigen::Isometry3d& target_from_camera, const Eigen::Vector3d& up,
                             DropOff& drop_off) {
  drop_off = DropOff();
  if (labels.empty() || depth.empty() || labels.size() != depth.size() ||
      labels.type() != CV_8UC1 || !(up.norm() > 0.5)) {
    return false;
  }
  if (depth.type() == CV_16UC1) {
    return detectTyped<std::uint16_t>(labels, depth, intrinsics, target_from_camera, up, drop_off);
  }
  if (depth.type() == CV_32FC1) {
    return detectTyped<float>(labels, depth, intrinsics, target_from_camera, up, drop_off);
  }
  return false;
}

void fillDropOffEstimate(const DropOff& drop_off, const Eigen::Vector3d& up,
                         StairEstimate& estimate) {
  const bool gravity_aligned = estimate.gravity_aligned;
  estimate.clear();
  estimate.gravity_aligned = gravity_aligned;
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

}  // namespace stairnet
