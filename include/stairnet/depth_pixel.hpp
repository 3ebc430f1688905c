#pragma once

#include <cstdint>
#include <limits>

#include <opencv2/core.hpp>

namespace stairnet {

// One pixel's value in metres: CV_16UC1 millimetres or CV_32FC1 metres (loops that know the
// image's type read rows with these instead of depthMetres' per-pixel checks).
inline float depthValueMetres(std::uint16_t millimetres) { return 0.001f * millimetres; }
inline float depthValueMetres(float metres) { return metres; }

// A depth in metres is a measurement: positive and finite (0 marks a missing pixel).
inline bool isValidDepth(float z) {
  // The negated comparisons also reject NaN.
  return z > 0.0f && z <= std::numeric_limits<float>::max();
}

// isValidDepth(depthValueMetres(pixel)) without the conversion, which keeps per-pixel loops
// vectorized: every non-zero millimetre value is a measurement.
inline bool hasDepth(std::uint16_t millimetres) { return millimetres != 0; }
inline bool hasDepth(float metres) { return isValidDepth(metres); }

// Metres at pixel (col, row) of a depth image, CV_16UC1 millimetres (0 = invalid) or CV_32FC1
// metres; NaN where the depth is invalid (<= 0, NaN, infinite), outside the image, or the image
// has another type.
inline float depthMetres(const cv::Mat& depth, int col, int row) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  if (col < 0 || row < 0 || col >= depth.cols || row >= depth.rows) return kNaN;
  float z = kNaN;
  if (depth.type() == CV_16UC1) {
    z = depthValueMetres(depth.at<std::uint16_t>(row, col));
  } else if (depth.type() == CV_32FC1) {
    z = depthValueMetres(depth.at<float>(row, col));
  }
  return isValidDepth(z) ? z : kNaN;
}

}  // namespace stairnet
