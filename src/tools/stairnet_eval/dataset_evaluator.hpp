#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stairnet/dataset_reader.hpp"
#include "stairnet/metrics.hpp"
#include "stairnet/pipeline.hpp"

namespace stairnet {

// Per-stage times of the deployed pipeline over a data set (milliseconds, median over images).
struct EvaluationTimings {
  double preprocess_ms = 0.0;
  double inference_ms = 0.0;
  double postprocess_ms = 0.0;
  double total_ms = 0.0;
};

struct EvaluationReport {
  EvaluationMetrics metrics;
  MetricsAccumulator::Confusion confusion{};
  int images = 0;
  int input_size = 0;
  long long linked_lines = 0;  // stair lines the linker found over all images
  EvaluationTimings timings;
};

// Runs the deployed pipeline (ONNX model through OpenCV DNN, the core's preprocessing and
// post-processing) over a data set in the public layout and accumulates the metrics of
// training/metrics.py. The dataset images are letter-boxed squares already, so each is resized
// to the model's input size exactly as training/evaluate.py does (INTER_AREA when shrinking,
// INTER_LINEAR when enlarging) and then given to the pipeline; its letterbox is then the
// identity and the network sees the same values in both evaluators.
class DatasetEvaluator {
 public:
  explicit DatasetEvaluator(const PipelineConfig& config);

  const ModelInfo& modelInfo() const { return pipeline_.modelInfo(); }

  // Evaluates one sample into `metrics` and returns its pipeline timings.
  StageTimings evaluate(const DatasetSample& sample, MetricsAccumulator& metrics);

  // The whole folder (at most max_images samples in name order when > 0). `progress` (may be
  // empty) is called after each image with the number done and the total.
  EvaluationReport evaluateFolder(const std::string& root, int max_images,
                                  const std::function<void(int, int)>& progress);

 private:
  Pipeline pipeline_;
  Detection detection_;
  NetworkOutputs target_;
  std::array<cv::Mat, kLineTypeCount> target_masks_;
  std::vector<LabeledLine> lines_;
  cv::Mat resized_image_;
  cv::Mat resized_gray_;
  cv::Mat ground_truth_classes_;
};

}  // namespace stairnet
