#include "stairnet/class_mask.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace stairnet {
namespace {

void checkLetterboxMatches(const cv::Mat& blob, int channels, const Letterbox& letterbox,
                           const char* tensor) {
  if (blob.dims != 4 || blob.type() != CV_32F || blob.size[0] != 1 || blob.size[1] != channels ||
      blob.size[2] != blob.size[3]) {
    throw std::invalid_argument(std::string("network output '") + tensor + "' must be a 1x" +
                                std::to_string(channels) + "xSxS CV_32F blob");
  }
  if (blob.size[2] != letterbox.inputSize()) {
    throw std::invalid_argument(std::string("network output '") + tensor + "' is " +
                                std::to_string(blob.size[2]) +
                                " px square but the letterbox is for " +
                                std::to_string(letterbox.inputSize()) + " px input");
  }
}

// For each image pixel index along one axis, the input pixel whose area contains the image
// pixel's centre: exact nearest-neighbour sampling through the letterbox.
void sourceIndices(int image_extent, int padding, double scale, int input_size,
                   std::vector<int>& indices) {
  indices.resize(static_cast<size_t>(image_extent));
  for (int i = 0; i < image_extent; ++i) {
    const int source = static_cast<int>(std::floor((i + 0.5 + padding) * scale));
    indices[static_cast<size_t>(i)] = std::clamp(source, 0, input_size - 1);
  }
}

}  // namespace

void ClassMaskMapper::run(const NetworkOutputs& outputs, const Letterbox& letterbox,
                          cv::Mat& class_mask) {
  checkLetterboxMatches(outputs.segmentation, kSegmentationClasses, letterbox, "segmentation");
  const int input_size = letterbox.inputSize();
  const cv::Size image_size = letterbox.imageSize();
  sourceIndices(image_size.width, letterbox.padding().x, letterbox.scale(), input_size,
                source_cols_);
  sourceIndices(image_size.height, letterbox.padding().y, letterbox.scale(), input_size,
                source_rows_);

  // Argmax only where the image lies in the input (the indices are monotonic); ties go to the
  // lower class, NaN logits to background.
  input_mask_.create(input_size, input_size, CV_8U);
  const int first_col = source_cols_.front();
  const int last_col = source_cols_.back();
  const cv::Mat background = outputs.segmentationMap(kBackground);
  const cv::Mat riser = outputs.segmentationMap(kRiser);
  const cv::Mat tread = outputs.segmentationMap(kTread);
  for (int y = source_rows_.front(); y <= source_rows_.back(); ++y) {
    const float* b = background.ptr<float>(y);
    const float* r = riser.ptr<float>(y);
    const float* t = tread.ptr<float>(y);
    uchar* out = input_mask_.ptr<uchar>(y);
    for (int x = first_col; x <= last_col; ++x) {
      const bool riser_wins = r[x] > b[x];
      const float best = riser_wins ? r[x] : b[x];
      out[x] = t[x] > best ? uchar{kTread} : riser_wins ? uchar{kRiser} : uchar{kBackground};
    }
  }

  class_mask.create(image_size, CV_8U);
  for (int v = 0; v < image_size.height; ++v) {
    uchar* out = class_mask.ptr<uchar>(v);
    const int source_row = source_rows_[static_cast<size_t>(v)];
    if (v > 0 && source_row == source_rows_[static_cast<size_t>(v) - 1]) {
      std::memcpy(out, class_mask.ptr<uchar>(v - 1), static_cast<size_t>(image_size.width));
      continue;
    }
    const uchar* source = input_mask_.ptr<uchar>(source_row);
    for (int u = 0; u < image_size.width; ++u)
      out[u] = source[source_cols_[static_cast<size_t>(u)]];
  }
}

void mapDepthEstimate(const NetworkOutputs& outputs, const Letterbox& letterbox,
                      cv::Mat& depth_estimate) {
  checkLetterboxMatches(outputs.depth, 1, letterbox, "depth");
  // WARP_INVERSE_MAP: the matrix maps each destination (image) pixel to its source (input) pixel.
  cv::warpAffine(outputs.depthMap(), depth_estimate, letterbox.imageToInputTransform(),
                 letterbox.imageSize(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
}

}  // namespace stairnet
