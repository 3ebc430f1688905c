#pragma once

#include <cstdint>
#include <limits>

#include <opencv2/core.hpp>

namespace stairnet {

// Metres at pixel (col, row) of a depth image, CV_16UC1 millimetres (0 = invalid) or CV_32FC1
// metres; NaN where the depth is invalid (<= 0, NaN, infinite), outside the image, or the image
// has another type.
inline float depthMetres(const cv::Mat& depth, int col, int row) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  if (col < 0 || row < 0 || col >= depth.cols || row >= depth.rows) return kNaN;
  float z = kNaN;
  if (depth.type() == CV_16UC1) {
    z = 0.001f * depth.at<std::uint16_t>(row, col);
  } else if (depth.type() == CV_32FC1) {
    z = depth.at<float>(row, col);
  }
  // The negated comparisons also reject NaN.
  return z > 0.0f && z <= std::numeric_limits<float>::max() ? z : kNaN;
}

}  // namespace stairnet
