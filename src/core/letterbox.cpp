#include "stairnet/letterbox.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace stairnet {

Letterbox::Letterbox(cv::Size image_size, int input_size)
    : image_size_(image_size), input_size_(input_size) {
  if (image_size.width <= 0 || image_size.height <= 0) {
    throw std::invalid_argument("Letterbox: image size " + std::to_string(image_size.width) + "x" +
                                std::to_string(image_size.height) + " is not positive");
  }
  if (input_size <= 0) {
    throw std::invalid_argument("Letterbox: input size " + std::to_string(input_size) +
                                " is not positive");
  }
  padded_side_ = std::max(image_size.width, image_size.height);
  padding_ = {(padded_side_ - image_size.width) / 2, (padded_side_ - image_size.height) / 2};
  scale_ = static_cast<double>(input_size) / padded_side_;
}

cv::Point2f Letterbox::imageToInput(cv::Point2f image_point) const {
  return {static_cast<float>((image_point.x + padding_.x) * scale_),
          static_cast<float>((image_point.y + padding_.y) * scale_)};
}

cv::Point2f Letterbox::inputToImage(cv::Point2f input_point) const {
  return {static_cast<float>(input_point.x / scale_ - padding_.x),
          static_cast<float>(input_point.y / scale_ - padding_.y)};
}

// cv::warpAffine addresses pixels by index (pixel i centred at i), whereas imageToInput uses
// continuous coordinates (pixel i centred at i + 0.5): index = continuous - 0.5 on both sides.
cv::Matx23d Letterbox::imageToInputTransform() const {
  const double s = scale_;
  return {s,   0.0, (padding_.x + 0.5) * s - 0.5,  //
          0.0, s,   (padding_.y + 0.5) * s - 0.5};
}

cv::Matx23d Letterbox::inputToImageTransform() const {
  const double inv = 1.0 / scale_;
  return {inv, 0.0, 0.5 * inv - 0.5 - padding_.x,  //
          0.0, inv, 0.5 * inv - 0.5 - padding_.y};
}

namespace {

// Where the image's rows (or columns) land in the network input when the image is resized on its
// own instead of as part of the padded square: [begin, begin + count). True only when that gives
// exactly the padded square's result. cv::resize (INTER_LINEAR, downscaling) samples output i at
// float((i + 0.5) * scale - 0.5) in the source: the image alone must be scaled by the same ratio,
// its first output must start the same sampling pattern (same integer part shifted by the
// padding, same fraction, at every output), and the outputs outside the range then read padding
// only (zero).
bool imageRangeInInput(int extent, int padding, int side, int input_size, int& begin, int& count) {
  if (side < input_size) return false;  // upscaling blends the first image row with padding
  const long long scaled_padding = static_cast<long long>(padding) * input_size;
  const long long scaled_extent = static_cast<long long>(extent) * input_size;
  if (scaled_padding % side != 0 || scaled_extent % side != 0) return false;
  begin = static_cast<int>(scaled_padding / side);
  count = static_cast<int>(scaled_extent / side);
  if (count <= 0) return false;
  const double scale = 1.0 / (static_cast<double>(input_size) / side);  // as cv::resize does
  for (int i = 0; i < count; ++i) {
    const auto local = static_cast<float>((i + 0.5) * scale - 0.5);
    const auto global = static_cast<float>((i + begin + 0.5) * scale - 0.5);
    const float local_floor = std::floor(local), global_floor = std::floor(global);
    if (global_floor - local_floor != static_cast<float>(padding) ||
        global - global_floor != local - local_floor) {
      return false;
    }
  }
  return true;
}

}  // namespace

Preprocessor::Preprocessor(InputNormalization normalization) : normalization_(normalization) {
  for (int channel = 0; channel < 3; ++channel) {
    if (!(normalization.std[channel] != 0.0)) {
      throw std::invalid_argument("Preprocessor: normalization std[" + std::to_string(channel) +
                                  "] is zero");
    }
    // Same float arithmetic as the training code: (v * scale - mean) / std.
    const auto scale = static_cast<float>(normalization.scale);
    const auto mean = static_cast<float>(normalization.mean[channel]);
    const auto std_dev = static_cast<float>(normalization.std[channel]);
    for (int value = 0; value < 256; ++value) {
      value_lut_[channel][value] = (static_cast<float>(value) * scale - mean) / std_dev;
    }
  }
}

const Letterbox& Preprocessor::run(const cv::Mat& image, ColorOrder order, int input_size,
                                   cv::Mat& blob) {
  if (image.empty()) throw std::invalid_argument("Preprocessor: the image is empty");
  if (image.depth() != CV_8U) {
    throw std::invalid_argument("Preprocessor: image type " + cv::typeToString(image.type()) +
                                " is not supported (8-bit images only)");
  }
  const int expected_channels = order == ColorOrder::kGray ? 1 : 3;
  if (image.channels() != expected_channels) {
    throw std::invalid_argument("Preprocessor: image type " + cv::typeToString(image.type()) +
                                " does not match colour order " +
                                (order == ColorOrder::kGray  ? "gray (needs 1 channel)"
                                 : order == ColorOrder::kRGB ? "RGB (needs 3 channels)"
                                                             : "BGR (needs 3 channels)"));
  }
  letterbox_ = Letterbox(image.size(), input_size);

  const cv::Point pad = letterbox_.padding();
  const int side = letterbox_.paddedSide();
  const cv::Mat* resized = &image;
  cv::Rect region;  // the image in the input, when it can be resized without the padding
  const bool padded = side != image.cols || side != image.rows;
  if (padded && side != input_size &&
      imageRangeInInput(image.cols, pad.x, side, input_size, region.x, region.width) &&
      imageRangeInInput(image.rows, pad.y, side, input_size, region.y, region.height)) {
    // Same pixels as padding and resizing the square, without writing and reading the square.
    resized_.create(input_size, input_size, image.type());
    resized_.rowRange(0, region.y).setTo(cv::Scalar::all(0));
    resized_.rowRange(region.y + region.height, input_size).setTo(cv::Scalar::all(0));
    resized_.rowRange(region.y, region.y + region.height)
        .colRange(0, region.x)
        .setTo(cv::Scalar::all(0));
    resized_.rowRange(region.y, region.y + region.height)
        .colRange(region.x + region.width, input_size)
        .setTo(cv::Scalar::all(0));
    cv::Mat inside = resized_(region);
    const uchar* target = inside.data;
    cv::resize(image, inside, region.size(), 0.0, 0.0, cv::INTER_LINEAR);
    if (inside.data != target) throw std::logic_error("Preprocessor: resize reallocated");
    resized = &resized_;
  } else {
    if (padded) {
      cv::copyMakeBorder(image, padded_, pad.y, side - image.rows - pad.y, pad.x,
                         side - image.cols - pad.x, cv::BORDER_CONSTANT, cv::Scalar::all(0));
      resized = &padded_;
    }
    if (side != input_size) {
      cv::resize(*resized, resized_, cv::Size(input_size, input_size), 0.0, 0.0, cv::INTER_LINEAR);
      resized = &resized_;
    }
  }

  const int blob_shape[] = {1, 3, input_size, input_size};
  blob.create(4, blob_shape, CV_32F);

  // Source channel feeding each network channel.
  int source_channel[3] = {0, 0, 0};
  if (order != ColorOrder::kGray) {
    const bool image_is_rgb = order == ColorOrder::kRGB;
    const bool swap = image_is_rgb != normalization_.network_expects_rgb;
    for (int channel = 0; channel < 3; ++channel)
      source_channel[channel] = swap ? 2 - channel : channel;
  }
  const int channels = resized->channels();
  const size_t plane_size = static_cast<size_t>(input_size) * input_size;
  float* planes[3];
  for (int channel = 0; channel < 3; ++channel) {
    planes[channel] = blob.ptr<float>() + channel * plane_size;
  }
  // One pass per row, all three planes from each pixel's bytes (three passes each read the row
  // again).
  const float* lut0 = value_lut_[0].data();
  const float* lut1 = value_lut_[1].data();
  const float* lut2 = value_lut_[2].data();
  for (int y = 0; y < input_size; ++y) {
    const uchar* row = resized->ptr<uchar>(y);
    const size_t offset = static_cast<size_t>(y) * input_size;
    float* out0 = planes[0] + offset;
    float* out1 = planes[1] + offset;
    float* out2 = planes[2] + offset;
    const uchar* source0 = row + source_channel[0];
    const uchar* source1 = row + source_channel[1];
    const uchar* source2 = row + source_channel[2];
    for (int x = 0; x < input_size; ++x) {
      const int at = x * channels;
      out0[x] = lut0[source0[at]];
      out1[x] = lut1[source1[at]];
      out2[x] = lut2[source2[at]];
    }
  }
  return letterbox_;
}

}  // namespace stairnet
