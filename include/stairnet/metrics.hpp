#pragma once

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

#include "stairnet/class_mask.hpp"
#include "stairnet/network_outputs.hpp"

namespace stairnet {

// The validation metrics of training/metrics.py, accumulated over a data set:
//   lines: a grid cell is predicted positive when its confidence is >= the threshold (0.5) and
//     is a ground-truth positive when its encodeLines mask is set; TP/FP/FN are summed over
//     both line types and all images; precision = TP/(TP+FP), recall = TP/(TP+FN),
//     IoU = TP/(TP+FP+FN) (0 when the denominator is 0).
//   segmentation: PA = correct pixels / all pixels; MPA = mean, over the classes present in
//     the ground truth, of that class's recall.
//   location: mean |error| per axis on ground-truth cells (x in cell widths, y in cell heights).
struct EvaluationMetrics {
  double precision = 0.0;
  double recall = 0.0;
  double iou = 0.0;
  double pa = 0.0;
  double mpa = 0.0;
  double loc_err_x = 0.0;
  double loc_err_y = 0.0;
  std::int64_t true_positives = 0;
  std::int64_t false_positives = 0;
  std::int64_t false_negatives = 0;
};

constexpr float kMetricConfidenceThreshold = 0.5f;

class MetricsAccumulator {
 public:
  using Confusion = std::array<std::array<std::int64_t, kSegmentationClasses>,
                               kSegmentationClasses>;  // [ground truth][predicted]

  explicit MetricsAccumulator(float threshold = kMetricConfidenceThreshold);

  float threshold() const { return threshold_; }

  // One line type: predicted confidence (R x C CV_32F) against the ground-truth mask (R x C
  // CV_8U, nonzero = line). Throws std::invalid_argument naming the mismatch.
  void addLineCells(const cv::Mat& confidence, const cv::Mat& ground_truth_mask);
  // One line type's location error: four predicted and four target channels (R x C CV_32F,
  // LocationChannel order) on the ground-truth cells.
  void addLocationError(const std::array<cv::Mat, kLocationChannels>& predicted,
                        const std::array<cv::Mat, kLocationChannels>& target,
                        const cv::Mat& ground_truth_mask);
  // Both line types of one image: `predicted` holds the network's heads, `target` the encoded
  // ground truth (encodeLines) with its masks.
  void addLines(const NetworkOutputs& predicted, const NetworkOutputs& target,
                const std::array<cv::Mat, kLineTypeCount>& ground_truth_masks);
  // Class maps of one image (CV_8U SurfaceClass values, same size).
  void addSegmentation(const cv::Mat& predicted_classes, const cv::Mat& ground_truth_classes);

  // Sums the counts of another accumulator (same threshold) into this one.
  void merge(const MetricsAccumulator& other);

  const Confusion& confusion() const { return confusion_; }
  EvaluationMetrics result() const;

 private:
  float threshold_;
  std::int64_t true_positives_ = 0;
  std::int64_t false_positives_ = 0;
  std::int64_t false_negatives_ = 0;
  std::array<double, 2> location_abs_error_{};  // summed |error| for x and y
  std::int64_t location_count_ = 0;             // coordinates summed per axis
  Confusion confusion_{};
};

}  // namespace stairnet
