#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "stairnet/letterbox.hpp"
#include "stairnet/network_outputs.hpp"

namespace stairnet {

// Segmentation classes, in the network's channel order and the dataset's label order.
enum SurfaceClass : std::uint8_t { kBackground = 0, kRiser = 1, kTread = 2 };

// Argmax of the segmentation logits, mapped back through the letterbox to a CV_8U class mask
// at the camera resolution (nearest neighbour, so classes never blend). Buffers are reused.
class ClassMaskMapper {
 public:
  void run(const NetworkOutputs& outputs, const Letterbox& letterbox, cv::Mat& class_mask);

 private:
  cv::Mat input_mask_;
  // Input row/column sampled by each image row/column (nearest through the letterbox).
  std::vector<int> source_rows_;
  std::vector<int> source_cols_;
};

// The depth head (S x S, [0, 1]) mapped back to the camera resolution (bilinear), CV_32F.
void mapDepthEstimate(const NetworkOutputs& outputs, const Letterbox& letterbox,
                      cv::Mat& depth_estimate);

}  // namespace stairnet
