#include "stairnet/network_outputs.hpp"

#include <stdexcept>
#include <string>

namespace stairnet {
namespace {

void allocateBlob(cv::Mat& blob, int channels, int rows, int cols) {
  const int shape[] = {1, channels, rows, cols};
  blob.create(4, shape, CV_32F);
  blob.setTo(0.0f);
}

}  // namespace

void NetworkOutputs::allocate(int input_size, int grid_rows, int grid_cols) {
  if (input_size <= 0 || grid_rows <= 0 || grid_cols <= 0) {
    throw std::invalid_argument(
        "NetworkOutputs::allocate: input size " + std::to_string(input_size) + " and grid " +
        std::to_string(grid_rows) + "x" + std::to_string(grid_cols) + " must be positive");
  }
  for (int type = 0; type < kLineTypeCount; ++type) {
    allocateBlob(confidence[type], 1, grid_rows, grid_cols);
    allocateBlob(location[type], kLocationChannels, grid_rows, grid_cols);
  }
  allocateBlob(segmentation, kSegmentationClasses, input_size, input_size);
  allocateBlob(depth, 1, input_size, input_size);
}

cv::Mat NetworkOutputs::confidenceMap(LineType type) const {
  return blobChannel(confidence[static_cast<int>(type)], 0);
}

cv::Mat NetworkOutputs::locationMap(LineType type, int channel) const {
  return blobChannel(location[static_cast<int>(type)], channel);
}

cv::Mat NetworkOutputs::segmentationMap(int class_index) const {
  return blobChannel(segmentation, class_index);
}

cv::Mat NetworkOutputs::depthMap() const { return blobChannel(depth, 0); }

cv::Mat blobChannel(const cv::Mat& blob, int channel) {
  if (blob.dims != 4 || blob.size[0] != 1 || blob.type() != CV_32F || !blob.isContinuous()) {
    throw std::invalid_argument("blobChannel: expected a continuous 1xCxHxW CV_32F blob, got " +
                                std::to_string(blob.dims) + "-D " + cv::typeToString(blob.type()));
  }
  if (channel < 0 || channel >= blob.size[1]) {
    throw std::invalid_argument("blobChannel: channel " + std::to_string(channel) +
                                " out of range for a blob with " + std::to_string(blob.size[1]) +
                                " channels");
  }
  // A 2-D (C*H) x W header that shares the blob's memory and reference count, then the rows of
  // one channel: no copy, and the view keeps the buffer alive.
  const int rows = blob.size[2];
  const int planes_shape[] = {blob.size[1] * rows, blob.size[3]};
  return blob.reshape(1, 2, planes_shape).rowRange(channel * rows, (channel + 1) * rows);
}

}  // namespace stairnet
