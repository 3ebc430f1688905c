#pragma once

#include <array>

#include <opencv2/core.hpp>

namespace stairnet {

// Geometry of the network's letterbox: the camera image is zero-padded to a square (centred:
// top/bottom for landscape, left/right for portrait; an odd remainder goes to the bottom/right),
// then resized to input_size x input_size. Coordinates are continuous pixel coordinates (pixel
// i spans [i, i+1)), so both directions are exact affine maps.
class Letterbox {
 public:
  Letterbox() = default;
  Letterbox(cv::Size image_size, int input_size);

  cv::Size imageSize() const { return image_size_; }
  int inputSize() const { return input_size_; }
  // Side of the padded square, in image pixels.
  int paddedSide() const { return padded_side_; }
  // Padding added on the left and top, in image pixels.
  cv::Point padding() const { return padding_; }
  // input pixels per image pixel.
  double scale() const { return scale_; }

  cv::Point2f imageToInput(cv::Point2f image_point) const;
  cv::Point2f inputToImage(cv::Point2f input_point) const;
  // 2x3 affine transform image -> input (for cv::warpAffine) and its inverse. These act on pixel
  // indices (pixel i centred at i, as warpAffine samples), so they include the half-pixel shift
  // between the two grids; use imageToInput/inputToImage for continuous coordinates.
  cv::Matx23d imageToInputTransform() const;
  cv::Matx23d inputToImageTransform() const;

 private:
  cv::Size image_size_;
  int input_size_ = 0;
  int padded_side_ = 0;
  cv::Point padding_;
  double scale_ = 1.0;
};

enum class ColorOrder { kRGB, kBGR, kGray };

// How pixel values become network input: value' = (value * scale - mean) / std per channel,
// channels in network order (RGB for StairNetV3).
struct InputNormalization {
  double scale = 1.0 / 255.0;
  cv::Scalar mean = {0.5, 0.5, 0.5};
  cv::Scalar std = {0.5, 0.5, 0.5};
  bool network_expects_rgb = true;
};

// Turns camera images into the network's NCHW float blob. Keeps its intermediate images, so
// after the first frame of a given size no large buffer is allocated again.
class Preprocessor {
 public:
  explicit Preprocessor(InputNormalization normalization = {});

  // image: 8-bit, 3 channels (order given by `order`) or 1 channel (kGray, replicated).
  // blob: 1x3xSxS CV_32F, reallocated only when its shape changes. Returns the letterbox used.
  const Letterbox& run(const cv::Mat& image, ColorOrder order, int input_size, cv::Mat& blob);

 private:
  InputNormalization normalization_;
  Letterbox letterbox_;
  cv::Mat padded_;
  cv::Mat resized_;
  // Per network channel: normalized value of each 8-bit level (exact, and cheaper than maths).
  std::array<std::array<float, 256>, 3> value_lut_{};
};

}  // namespace stairnet
