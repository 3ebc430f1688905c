#pragma once

#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "stairnet/class_mask.hpp"
#include "stairnet/line_linker.hpp"
#include "stairnet/model.hpp"
#include "stairnet/surface_cloud.hpp"

namespace stairnet {

struct PostProcessParams {
  LinkerParams linker;
  CloudParams cloud;
  // Cells above this confidence are reported in Detection::cells (the linker applies its own,
  // higher threshold).
  float cell_confidence = 0.5f;
  bool compute_class_mask = true;
  bool compute_depth_estimate = false;
};

struct PipelineConfig {
  ModelOptions model;
  PostProcessParams post;
};

// One camera frame. depth (optional): aligned to the image, CV_16UC1 mm or CV_32FC1 m, with
// the depth camera's intrinsics; when its resolution differs from the image's, the class mask
// is resampled to the depth resolution.
struct FrameInput {
  cv::Mat image;
  ColorOrder order = ColorOrder::kRGB;
  cv::Mat depth;
  PinholeIntrinsics depth_intrinsics;
};

struct StageTimings {
  double preprocess_ms = 0.0;
  double inference_ms = 0.0;
  // CPU time of the whole process during the forward pass (OpenCV's worker threads included).
  double inference_cpu_ms = 0.0;
  double decode_link_ms = 0.0;
  double mask_ms = 0.0;
  double cloud_ms = 0.0;
  double total_ms = 0.0;
};

// Everything found in one frame, in camera-image pixels (lines, cells, mask) and the depth
// camera's optical frame (clouds).
struct Detection {
  Letterbox letterbox;
  std::vector<CellSegment> cells;
  std::vector<StairLine> lines;
  cv::Mat class_mask;      // CV_8U, image size, SurfaceClass values (empty when disabled)
  cv::Mat depth_estimate;  // CV_32F, image size, [0, 1] (empty when disabled)
  SurfaceClouds clouds;
  bool has_depth = false;
  StageTimings timings;
};

// Network outputs -> Detection: decoding, linking, mask mapping, clouds. No model needed, so
// tests and benchmarks drive it with encoded ground truth.
class PostProcessor {
 public:
  explicit PostProcessor(PostProcessParams params = {});

  const PostProcessParams& params() const { return params_; }
  void setParams(const PostProcessParams& params);

  void run(const NetworkOutputs& outputs, const FrameInput& frame, const Letterbox& letterbox,
           Detection& detection);

 private:
  PostProcessParams params_;
  LineLinker linker_;
  ClassMaskMapper mask_mapper_;
  SurfaceCloudBuilder cloud_builder_;
  std::vector<CellSegment> type_cells_;
  std::vector<StairLine> type_lines_;
  cv::Mat depth_sized_mask_;
  // The mask for the clouds when compute_class_mask is off, and the colour image resampled to the
  // depth resolution when the two differ.
  cv::Mat cloud_mask_;
  cv::Mat depth_sized_image_;
};

// Model + preprocessing + post-processing. Not thread-safe: one Pipeline per thread.
class Pipeline {
 public:
  explicit Pipeline(const PipelineConfig& config);

  const ModelInfo& modelInfo() const { return model_.info(); }
  PostProcessor& postProcessor() { return post_; }
  const NetworkOutputs& lastOutputs() const { return outputs_; }

  void process(const FrameInput& frame, Detection& detection);

 private:
  StairNetModel model_;
  Preprocessor preprocessor_;
  PostProcessor post_;
  cv::Mat blob_;
  NetworkOutputs outputs_;
};

}  // namespace stairnet
