#include "stairnet/geometry/level_band_labels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "stairnet/class_mask.hpp"

namespace stairnet {

int LevelBandLabeler::label(const cv::Mat& depth_mm, const PinholeIntrinsics& intrinsics,
                            const Eigen::Vector3d& up_camera, cv::Mat& labels) {
  levels_.clear();
  if (depth_mm.type() != CV_16UC1 || labels.type() != CV_8UC1 || labels.size() != depth_mm.size() ||
      !intrinsics.valid() || !(up_camera.norm() > 0.5)) {
    return 0;
  }
  const int stride = std::max(params_.stride, 1);
  heights_.clear();
  tolerances_.clear();
  pixels_.clear();
  float low = 0.0f, high = 0.0f;
  for (int row = 0; row < depth_mm.rows; row += stride) {
    const std::uint16_t* depth = depth_mm.ptr<std::uint16_t>(row);
    const std::uint8_t* label_row = labels.ptr<std::uint8_t>(row);
    const double ray_y = (row - intrinsics.cy) / intrinsics.fy;
    for (int col = 0; col < depth_mm.cols; col += stride) {
      if (depth[col] == 0 || label_row[col] != kBackground) continue;
      const double z = 0.001 * depth[col];
      if (z > params_.max_range) continue;
      const double ray_x = (col - intrinsics.cx) / intrinsics.fx;
      const float height =
          static_cast<float>(z * (up_camera.x() * ray_x + up_camera.y() * ray_y + up_camera.z()));
      if (heights_.empty()) low = high = height;
      low = std::min(low, height);
      high = std::max(high, height);
      heights_.push_back(height);
      tolerances_.push_back(static_cast<float>(0.5 * params_.bin + params_.noise_per_m2 * z * z));
      pixels_.push_back(row * depth_mm.cols + col);
    }
  }
  const double weight = static_cast<double>(stride) * stride;
  if (heights_.size() * weight < params_.min_pixels) return 0;
  const int bins = static_cast<int>((high - low) / params_.bin) + 1;
  histogram_.assign(static_cast<std::size_t>(bins), 0);
  for (const float h : heights_) ++histogram_[static_cast<std::size_t>((h - low) / params_.bin)];
  // A level: a bin above both neighbours with enough pixels, far above the median bin around
  // it (the median of a window holding one level is that of the spread surfaces').
  const int reach = std::max(1, static_cast<int>(std::lround(params_.background / params_.bin)));
  for (int b = 0; b < bins; ++b) {
    const int count = histogram_[static_cast<std::size_t>(b)];
    // The noise spreads a level over its neighbour bins too.
    const int spread = count + (b > 0 ? histogram_[static_cast<std::size_t>(b - 1)] : 0) +
                       (b + 1 < bins ? histogram_[static_cast<std::size_t>(b + 1)] : 0);
    if (spread * weight < params_.min_pixels) continue;
    if (b > 0 && histogram_[static_cast<std::size_t>(b - 1)] > count) continue;
    if (b + 1 < bins && histogram_[static_cast<std::size_t>(b + 1)] >= count) continue;
    scratch_.clear();
    for (int n = std::max(0, b - reach); n <= std::min(bins - 1, b + reach); ++n) {
      scratch_.push_back(histogram_[static_cast<std::size_t>(n)]);
    }
    // Only bins within the heights seen: the image's top or bottom row of a wall is the
    // highest or lowest height, and no level.
    const auto middle = scratch_.begin() + static_cast<std::ptrdiff_t>(scratch_.size() / 2);
    std::nth_element(scratch_.begin(), middle, scratch_.end());
    if (count < params_.min_prominence * std::max(*middle, 1)) continue;
    // The level's height: the mean of its bin and the neighbours' heights. Its bin spans two
    // rows at least: along one image row a surface facing the camera has one height too (near
    // the horizon, where the noise along the rays does not move it).
    double sum = 0.0;
    int n = 0, top = depth_mm.rows, bottom = -1;
    for (std::size_t i = 0; i < heights_.size(); ++i) {
      const double offset = heights_[i] - (low + (b + 0.5) * params_.bin);
      if (std::abs(offset) > 1.5 * params_.bin) continue;
      sum += heights_[i];
      ++n;
      if (std::abs(offset) > 0.5 * params_.bin) continue;
      const int row = pixels_[i] / depth_mm.cols;
      top = std::min(top, row);
      bottom = std::max(bottom, row);
    }
    if (bottom > top) levels_.push_back(sum / n);
  }
  for (std::size_t i = 0; i < heights_.size(); ++i) {
    for (const double level : levels_) {
      if (std::abs(heights_[i] - level) > tolerances_[i]) continue;
      labels.at<std::uint8_t>(pixels_[i] / labels.cols, pixels_[i] % labels.cols) = kTread;
      break;
    }
  }
  return static_cast<int>(levels_.size());
}

}  // namespace stairnet
