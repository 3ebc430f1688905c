#include "stairnet/geometry/depth_surface_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "stairnet/class_mask.hpp"

namespace stairnet {

template <typename DepthT>
int DepthSurfaceClassifier::vote(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
                                 const Eigen::Vector3f& up_camera) {
  const DepthSampler<DepthT> sampler(depth, intrinsics);
  const int shift = gridShift(params_.grid);
  const int half_cell = (1 << shift) / 2;
  const int min_offset = std::max(params_.row_offset, 1);
  const int max_offset = std::max(params_.max_row_offset, min_offset);
  const float offset_per_metre =
      static_cast<float>(min_offset) / std::max(params_.reference_depth, 1e-3f);
  const int min_half_width = std::max(params_.half_width, 1);
  const int max_half_width = std::max(params_.max_half_width, min_half_width);
  int with_depth = 0;
  for (int cell_row = 0; cell_row < votes_.rows; ++cell_row) {
    float* vote_row = votes_.ptr<float>(cell_row);
    float* decided_row = decided_.ptr<float>(cell_row);
    cv::Vec3f* point_row = points_.ptr<cv::Vec3f>(cell_row);
    cv::Vec3f* normal_row = normals_.ptr<cv::Vec3f>(cell_row);
    const int row = (cell_row << shift) + half_cell;
    for (int cell_col = 0; cell_col < votes_.cols; ++cell_col) {
      const int col = (cell_col << shift) + half_cell;
      Eigen::Vector3f centre;
      if (!sampler.point(col, row, centre)) continue;
      ++with_depth;
      point_row[cell_col] = cv::Vec3f(centre.x(), centre.y(), centre.z());
      const int k = std::min(
          max_offset,
          std::max(min_offset, static_cast<int>(std::lround(offset_per_metre * centre.z()))));
      const float range_factor = centre.z() / std::max(params_.reference_depth, 1e-3f);
      const int half_width = std::min(
          max_half_width,
          std::max(min_half_width, static_cast<int>(std::lround(static_cast<float>(min_half_width) *
                                                                range_factor))));
      const float bend_noise = params_.bend_noise_per_m2 * centre.z() * centre.z();
      Eigen::Vector3f normal;
      const float verdict = chordVerdict(sampler, params_.thresholds, up_camera, col, row, k,
                                         centre, half_width, bend_noise, &normal);
      if (verdict == 0.0f) continue;
      vote_row[cell_col] = verdict;
      decided_row[cell_col] = 1.0f;
      if (verdict < 0.0f) normal_row[cell_col] = cv::Vec3f(normal.x(), normal.y(), normal.z());
    }
  }
  return with_depth;
}

template <typename DepthT>
void DepthSurfaceClassifier::spread(const cv::Mat& depth, cv::Mat& labels) {
  const int shift = gridShift(params_.grid);
  int counts[3] = {0, 0, 0};
  for (int row = 0; row < depth.rows; ++row) {
    const DepthT* depth_row = depth.ptr<DepthT>(row);
    const std::uint8_t* cell_labels = verdict_.ptr<std::uint8_t>(row >> shift);
    std::uint8_t* out = labels.ptr<std::uint8_t>(row);
    for (int col = 0; col < depth.cols; ++col) {
      const std::uint8_t label = isValidDepth(depthValueMetres(depth_row[col]))
                                     ? cell_labels[col >> shift]
                                     : static_cast<std::uint8_t>(kBackground);
      out[col] = label;
      ++counts[label];
    }
  }
  tread_pixels_ = counts[kTread];
  riser_pixels_ = counts[kRiser];
}

bool DepthSurfaceClassifier::classify(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
                                      const Eigen::Vector3d& up_camera, cv::Mat& labels) {
  failure_.clear();
  tread_pixels_ = 0;
  riser_pixels_ = 0;
  labels.create(std::max(depth.rows, 0), std::max(depth.cols, 0), CV_8UC1);
  labels.setTo(kBackground);
  if (depth.empty()) {
    failure_ = "depth image is empty";
    return false;
  }
  if (depth.type() != CV_16UC1 && depth.type() != CV_32FC1) {
    failure_ = "depth encoding is neither 16UC1 (mm) nor 32FC1 (m)";
    return false;
  }
  const double up_norm = up_camera.norm();
  if (!(up_norm > 1e-9) || !std::isfinite(up_norm)) {
    failure_ = "gravity unknown: no up direction for the depth camera";
    return false;
  }
  const Eigen::Vector3f up = (up_camera / up_norm).cast<float>();

  resetVoteGrids(depth.size(), gridShift(params_.grid), votes_, decided_);
  points_.create(votes_.size(), CV_32FC3);
  points_.setTo(cv::Scalar::all(0.0));
  normals_.create(votes_.size(), CV_32FC3);
  const int with_depth = depth.type() == CV_16UC1 ? vote<std::uint16_t>(depth, intrinsics, up)
                                                  : vote<float>(depth, intrinsics, up);
  if (with_depth == 0) {
    failure_ = "depth has no valid pixels";
    return false;
  }

  wall_filter_.apply(votes_, points_, normals_, 1 << gridShift(params_.grid), intrinsics.fy, up);
  // Per cell, the class its points go to (decided once per cell, not per point).
  poolChordVotes(votes_, decided_, cv::Size(params_.window_cells_wide, params_.window_cells_high),
                 params_.min_decided, params_.min_vote, verdict_);
  if (depth.type() == CV_16UC1) {
    spread<std::uint16_t>(depth, labels);
  } else {
    spread<float>(depth, labels);
  }
  return true;
}

}  // namespace stairnet
