#pragma once
// Generated 640x480 D435i-like frames with at least 10 % stair pixels and the network outputs a
// perfect network would give for them: shared by the post-processing (Table 4) and the surface
// extraction (ours vs PCL) benchmarks, so both measure the same scenes.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stairnet/class_mask.hpp"
#include "stairnet/letterbox.hpp"
#include "stairnet/line_encoder.hpp"
#include "stairnet/network_outputs.hpp"
#include "stairnet/synth/frame_generator.hpp"

namespace stairnet {
namespace bench {

const cv::Size kBenchImageSize(640, 480);
constexpr int kBenchNetworkInput = 512;
constexpr double kMinStairFraction = 0.10;

inline double stairFraction(const cv::Mat& class_mask) {
  return 1.0 - static_cast<double>(cv::countNonZero(class_mask == kBackground)) /
                   static_cast<double>(class_mask.total());
}

// The first `count` generated frames (seeds 0, 1, ...) with at least 10 % stair pixels, sensor
// effects on (D435i-like depth noise and holes).
inline std::vector<synth::SyntheticFrame> stairFrames(int count) {
  std::vector<synth::SyntheticFrame> frames;
  synth::FrameGenerator generator;
  const PinholeIntrinsics intrinsics = synth::d435iColorIntrinsics(kBenchImageSize);
  for (std::uint64_t seed = 0; static_cast<int>(frames.size()) < count && seed < 200; ++seed) {
    synth::SyntheticFrame frame;
    generator.generate(seed, intrinsics, frame);
    if (stairFraction(frame.class_mask) >= kMinStairFraction) frames.push_back(std::move(frame));
  }
  return frames;
}

// Segmentation logits at the network input from the ground-truth mask pushed through the
// letterbox (nearest neighbour), +4 on the true class and -4 elsewhere.
inline void truthShapedSegmentation(const cv::Mat& truth, const Letterbox& letterbox,
                                    NetworkOutputs& outputs) {
  cv::Mat input_classes;
  cv::warpAffine(truth, input_classes, cv::Mat(letterbox.imageToInputTransform()),
                 cv::Size(letterbox.inputSize(), letterbox.inputSize()), cv::INTER_NEAREST,
                 cv::BORDER_CONSTANT, cv::Scalar(kBackground));
  for (int c = 0; c < kSegmentationClasses; ++c) {
    cv::Mat logits = outputs.segmentationMap(c);
    logits.setTo(-4.0f);
    logits.setTo(4.0f, input_classes == c);
  }
}

// All six heads of a perfect network for `frame` at kBenchNetworkInput: the visible ground-truth
// lines encoded by the training label rule, the segmentation from the class mask.
inline void truthShapedOutputs(const synth::SyntheticFrame& frame, NetworkOutputs& outputs) {
  const Letterbox letterbox(frame.bgr.size(), kBenchNetworkInput);
  outputs.allocate(kBenchNetworkInput, kBenchNetworkInput / 8, kBenchNetworkInput / 16);
  std::vector<LabeledLine> lines;
  for (const synth::GroundTruthLine& truth : frame.lines) {
    LabeledLine line = truth.line;
    line.start = letterbox.imageToInput(line.start);
    line.end = letterbox.imageToInput(line.end);
    lines.push_back(line);
  }
  encodeLines(lines, outputs);
  truthShapedSegmentation(frame.class_mask, letterbox, outputs);
}

}  // namespace bench
}  // namespace stairnet
