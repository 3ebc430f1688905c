#include "stairnet/geometry/depth_surface_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "stairnet/class_mask.hpp"

namespace stairnet {
namespace {

// std::lround of a non-negative value (capped far beyond any offset), inline: the libm call
// cost about as much as a cell's vote arithmetic. Exact: a float plus 0.5 is exact in double.
int roundNonNegative(float value) {
  return static_cast<int>(static_cast<double>(std::min(value, 1e6f)) + 0.5);
}

}  // namespace

template <typename DepthT>
int DepthSurfaceClassifier::vote(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
                                 const Eigen::Vector3f& up_camera) {
  DepthSampler<DepthT> sampler(depth, intrinsics);
  const int shift = gridShift(params_.grid);
  const int half_cell = (1 << shift) / 2;
  // First every cell centre's point, which the chords then take where they end on one.
  int with_depth = 0;
  const float none = std::numeric_limits<float>::quiet_NaN();
  for (int cell_row = 0; cell_row < points_.rows; ++cell_row) {
    cv::Vec3f* point_row = points_.ptr<cv::Vec3f>(cell_row);
    const int row = (cell_row << shift) + half_cell;
    for (int cell_col = 0; cell_col < points_.cols; ++cell_col) {
      Eigen::Vector3f centre;
      if (sampler.point((cell_col << shift) + half_cell, row, centre)) {
        point_row[cell_col] = cv::Vec3f(centre.x(), centre.y(), centre.z());
        ++with_depth;
      } else {
        point_row[cell_col] = cv::Vec3f(none, none, none);
      }
    }
  }
  sampler.cell_points = &points_;
  sampler.cell_shift = shift;

  const int min_offset = std::max(params_.row_offset, 1);
  const int max_offset = std::max(params_.max_row_offset, min_offset);
  const float offset_per_metre =
      static_cast<float>(min_offset) / std::max(params_.reference_depth, 1e-3f);
  const int min_half_width = std::max(params_.half_width, 1);
  const int max_half_width = std::max(params_.max_half_width, min_half_width);
  // Per cell row: the chords' end points first, then every cell's tests in one loop
  // (DepthChordRow), then the votes.
  chord_offsets_.resize(static_cast<std::size_t>(votes_.cols));
  for (int cell_row = 0; cell_row < votes_.rows; ++cell_row) {
    float* vote_row = votes_.ptr<float>(cell_row);
    float* decided_row = decided_.ptr<float>(cell_row);
    const cv::Vec3f* point_row = points_.ptr<cv::Vec3f>(cell_row);
    cv::Vec3f* normal_row = normals_.ptr<cv::Vec3f>(cell_row);
    const int row = (cell_row << shift) + half_cell;
    chord_row_.reset(votes_.cols);
    int* const offsets = chord_offsets_.data();
    for (int cell_col = 0; cell_col < votes_.cols; ++cell_col) {
      const cv::Vec3f& cached = point_row[cell_col];
      if (std::isnan(cached[2])) continue;
      const int col = (cell_col << shift) + half_cell;
      const Eigen::Vector3f centre(cached[0], cached[1], cached[2]);
      const int k = std::min(max_offset,
                             std::max(min_offset, roundNonNegative(offset_per_metre * centre.z())));
      const float range_factor = centre.z() / std::max(params_.reference_depth, 1e-3f);
      const int half_width =
          std::min(max_half_width,
                   std::max(min_half_width,
                            roundNonNegative(static_cast<float>(min_half_width) * range_factor)));
      const float bend_noise = params_.bend_noise_per_m2 * centre.z() * centre.z();
      // The end points as DepthSampler::chord takes them: along (0, k) with half_width, along
      // (k, 0) with one pixel either side (zero where a point has no depth: its flag masks it).
      Eigen::Vector3f above = Eigen::Vector3f::Zero(), below = above;
      const bool down_ok = sampler.point(col, row - k, above, half_width) &&
                           sampler.point(col, row + k, below, half_width);
      chord_row_.setDown(cell_col, centre, down_ok, above, below, bend_noise);
      offsets[cell_col] = k;
    }
    chord_row_.decideDown(params_.thresholds, up_camera);
    for (int cell_col = 0; cell_col < votes_.cols; ++cell_col) {
      if (!chord_row_.needsAcross(cell_col)) continue;
      const int col = (cell_col << shift) + half_cell;
      const int k = offsets[cell_col];
      Eigen::Vector3f left = Eigen::Vector3f::Zero(), right = left;
      const bool across_ok =
          sampler.point(col - k, row, left, 1) && sampler.point(col + k, row, right, 1);
      chord_row_.setAcross(cell_col, across_ok, left, right);
    }
    chord_row_.decide(params_.thresholds, up_camera);
    for (int cell_col = 0; cell_col < votes_.cols; ++cell_col) {
      const float verdict = chord_row_.verdict(cell_col);
      if (verdict == 0.0f) continue;
      vote_row[cell_col] = verdict;
      decided_row[cell_col] = 1.0f;
      if (verdict < 0.0f) {
        const Eigen::Vector3f normal = chord_row_.riserNormal(cell_col);
        normal_row[cell_col] = cv::Vec3f(normal.x(), normal.y(), normal.z());
      }
    }
  }
  return with_depth;
}

template <typename DepthT>
void DepthSurfaceClassifier::spread(const cv::Mat& depth, cv::Mat& labels) {
  const int shift = gridShift(params_.grid);
  const int rows = depth.rows, cols = depth.cols;
  // Each cell row's verdicts widened to one per pixel column once, so that the pixel rows'
  // loops hold no gather and vectorize (the bounds are locals: a byte store may alias a Mat's).
  cell_row_labels_.resize(static_cast<std::size_t>(cols));
  std::uint8_t* const widened = cell_row_labels_.data();
  int treads = 0, risers = 0;
  for (int row = 0; row < rows; ++row) {
    if (row == 0 || (row >> shift) != ((row - 1) >> shift)) {
      const std::uint8_t* cell_labels = verdict_.ptr<std::uint8_t>(row >> shift);
      for (int col = 0; col < cols; ++col) widened[col] = cell_labels[col >> shift];
    }
    const DepthT* depth_row = depth.ptr<DepthT>(row);
    std::uint8_t* out = labels.ptr<std::uint8_t>(row);
    for (int col = 0; col < cols; ++col) {
      const std::uint8_t label = widened[col];  // loaded either way: no branch in the loop
      out[col] = hasDepth(depth_row[col]) ? label : std::uint8_t{kBackground};
    }
    for (int col = 0; col < cols; ++col) {
      treads += out[col] == kTread;
      risers += out[col] == kRiser;
    }
  }
  tread_pixels_ = treads;
  riser_pixels_ = risers;
}

// spread() writes every pixel of a success; a failure labels nothing.
bool DepthSurfaceClassifier::fail(const char* reason, cv::Mat& labels) {
  failure_ = reason;
  labels.setTo(kBackground);
  return false;
}

bool DepthSurfaceClassifier::classify(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
                                      const Eigen::Vector3d& up_camera, cv::Mat& labels) {
  failure_.clear();
  labelled_depth_ = depth;
  tread_pixels_ = 0;
  riser_pixels_ = 0;
  labels.create(std::max(depth.rows, 0), std::max(depth.cols, 0), CV_8UC1);
  if (depth.empty()) return fail("depth image is empty", labels);
  if (depth.type() != CV_16UC1 && depth.type() != CV_32FC1)
    return fail("depth encoding is neither 16UC1 (mm) nor 32FC1 (m)", labels);
  const double up_norm = up_camera.norm();
  if (!(up_norm > 1e-9) || !std::isfinite(up_norm))
    return fail("gravity unknown: no up direction for the depth camera", labels);
  const Eigen::Vector3f up = (up_camera / up_norm).cast<float>();

  resetVoteGrids(depth.size(), gridShift(params_.grid), votes_, decided_);
  points_.create(votes_.size(), CV_32FC3);  // vote() writes every cell
  normals_.create(votes_.size(), CV_32FC3);
  // Chords and labels on the depth with its specks' holes filled.
  const cv::Mat& sampled = sparse_filler_.fill(depth, filled_depth_) > 0 ? filled_depth_ : depth;
  const int with_depth = depth.type() == CV_16UC1 ? vote<std::uint16_t>(sampled, intrinsics, up)
                                                  : vote<float>(sampled, intrinsics, up);
  if (with_depth == 0) return fail("depth has no valid pixels", labels);

  wall_filter_.apply(votes_, points_, normals_, 1 << gridShift(params_.grid), intrinsics.fy, up);
  // Per cell, the class its points go to (decided once per cell, not per point).
  poolChordVotes(votes_, decided_, cv::Size(params_.window_cells_wide, params_.window_cells_high),
                 params_.min_decided, params_.min_vote, verdict_);
  labelled_depth_ = sampled;
  if (depth.type() == CV_16UC1) {
    spread<std::uint16_t>(sampled, labels);
  } else {
    spread<float>(sampled, labels);
  }
  return true;
}

}  // namespace stairnet
