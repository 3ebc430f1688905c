// Dense post-processing at 640x480 with a 512 input: class-mask mapping, riser/tread clouds, both
// together (target <= 2 ms median on the 2-core CI machine; the paper reports 6.9 ms depth
// processing + 3.5 ms cloud rebuild on an i9-13900), preprocessing, and the whole PostProcessor
// per stage on generated frames, side by side with the paper's Table 4.
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "stairnet/class_mask.hpp"
#include "stairnet/letterbox.hpp"
#include "stairnet/network_outputs.hpp"
#include "stairnet/pipeline.hpp"
#include "stairnet/surface_cloud.hpp"

#include "generated_stair_frames.hpp"

namespace stairnet {
namespace {

constexpr int kInput = 512;
const cv::Size kImage(640, 480);

// Segmentation logits of a staircase filling the middle of the view: alternating riser and
// tread bands over input x [96, 416), y [124, 380) -- about 40 % of the camera image -- with
// noise so that the argmax branches are not predictable.
NetworkOutputs stairOutputs() {
  NetworkOutputs outputs;
  outputs.allocate(kInput, 64, 32);
  cv::RNG rng(7);
  for (int c = 0; c < kSegmentationClasses; ++c) {
    cv::Mat logits = outputs.segmentationMap(c);
    rng.fill(logits, cv::RNG::UNIFORM, -0.5, 0.5);
  }
  cv::Mat background = outputs.segmentationMap(kBackground);
  background += 1.0;
  for (int band = 0; band < 8; ++band) {
    const cv::Rect rect(96, 124 + 32 * band, 320, 32);
    outputs.segmentationMap(band % 2 == 0 ? kRiser : kTread)(rect) += 2.0;
  }
  return outputs;
}

PinholeIntrinsics d435iColor() {
  PinholeIntrinsics k;
  k.fx = 615.0;
  k.fy = 615.0;
  k.cx = 320.0;
  k.cy = 240.0;
  k.width = kImage.width;
  k.height = kImage.height;
  return k;
}

// Aligned D435i-like depth: 0.6 - 4 m with about 5 % holes (0 = no measurement).
cv::Mat sensorDepth() {
  cv::Mat depth(kImage, CV_16UC1);
  cv::RNG rng(11);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const bool hole = rng.uniform(0.0, 1.0) < 0.05;
      depth.at<std::uint16_t>(v, u) = hole ? 0 : static_cast<std::uint16_t>(600 + 7 * v + u % 50);
    }
  }
  return depth;
}

cv::Mat cameraImage() {
  cv::Mat image(kImage, CV_8UC3);
  cv::randu(image, 0, 256);
  return image;
}

void BM_ClassMaskMapping(benchmark::State& state) {
  const NetworkOutputs outputs = stairOutputs();
  const Letterbox letterbox(kImage, kInput);
  ClassMaskMapper mapper;
  cv::Mat mask;
  for (auto _ : state) {
    mapper.run(outputs, letterbox, mask);
    benchmark::DoNotOptimize(mask.data);
  }
  state.counters["stair_fraction"] =
      1.0 - static_cast<double>(cv::countNonZero(mask == kBackground)) / mask.total();
}
BENCHMARK(BM_ClassMaskMapping)->Unit(benchmark::kMillisecond)->Repetitions(5);

void BM_SurfaceClouds(benchmark::State& state) {
  const NetworkOutputs outputs = stairOutputs();
  const Letterbox letterbox(kImage, kInput);
  ClassMaskMapper mapper;
  cv::Mat mask;
  mapper.run(outputs, letterbox, mask);
  const cv::Mat depth = sensorDepth();
  const cv::Mat image = cameraImage();
  SurfaceCloudBuilder builder;
  SurfaceClouds clouds;
  for (auto _ : state) {
    builder.build(mask, depth, d435iColor(), image, ColorOrder::kBGR, clouds);
    benchmark::DoNotOptimize(clouds.tread.points.data());
  }
  state.counters["points"] = static_cast<double>(clouds.riser.size() + clouds.tread.size());
}
BENCHMARK(BM_SurfaceClouds)->Unit(benchmark::kMillisecond)->Repetitions(5);

void BM_MaskAndClouds(benchmark::State& state) {
  const NetworkOutputs outputs = stairOutputs();
  const Letterbox letterbox(kImage, kInput);
  const cv::Mat depth = sensorDepth();
  const cv::Mat image = cameraImage();
  ClassMaskMapper mapper;
  SurfaceCloudBuilder builder;
  cv::Mat mask;
  SurfaceClouds clouds;
  for (auto _ : state) {
    mapper.run(outputs, letterbox, mask);
    builder.build(mask, depth, d435iColor(), image, ColorOrder::kBGR, clouds);
    benchmark::DoNotOptimize(clouds.tread.points.data());
  }
  state.counters["points"] = static_cast<double>(clouds.riser.size() + clouds.tread.size());
}
BENCHMARK(BM_MaskAndClouds)->Unit(benchmark::kMillisecond)->Repetitions(5);

void BM_Preprocess(benchmark::State& state) {
  const cv::Mat image = cameraImage();
  Preprocessor preprocessor;
  cv::Mat blob;
  for (auto _ : state) {
    preprocessor.run(image, ColorOrder::kBGR, kInput, blob);
    benchmark::DoNotOptimize(blob.data);
  }
}
BENCHMARK(BM_Preprocess)->Unit(benchmark::kMillisecond)->Repetitions(5);

// The bundled demo model's 256 px input, as the node runs it.
void BM_Preprocess256(benchmark::State& state) {
  const cv::Mat image = cameraImage();
  Preprocessor preprocessor;
  cv::Mat blob;
  for (auto _ : state) {
    preprocessor.run(image, ColorOrder::kBGR, 256, blob);
    benchmark::DoNotOptimize(blob.data);
  }
}
BENCHMARK(BM_Preprocess256)->Unit(benchmark::kMillisecond)->Repetitions(5);

// Table 4 of the paper, stage by stage: PostProcessor::run (everything after the forward pass) on
// six generated 640x480 D435i-like frames, fed with a perfect network's outputs (encoded
// ground-truth lines, ground-truth segmentation) and the frame's aligned sensor depth. The
// stage counters are PostProcessor's own stopwatches, averaged per frame:
//   decode_link_ms  "post-processing of CNN outputs": decode both line heads, link, map to image
//   mask_ms         "processing of depth image": segmentation argmax mapped to the camera image
//   cloud_ms        "rebuilding point cloud": depth pixels per class back-projected
// and the benchmark's own time is the "whole process".
void BM_Table4_PostProcessStages(benchmark::State& state) {
  static const std::vector<synth::SyntheticFrame> frames = bench::stairFrames(6);
  std::vector<NetworkOutputs> outputs(frames.size());
  std::vector<FrameInput> inputs(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    bench::truthShapedOutputs(frames[i], outputs[i]);
    inputs[i].image = frames[i].bgr;
    inputs[i].order = ColorOrder::kBGR;
    inputs[i].depth = frames[i].depth_mm;
    inputs[i].depth_intrinsics = frames[i].view.intrinsics;
  }
  const Letterbox letterbox(bench::kBenchImageSize, bench::kBenchNetworkInput);
  PostProcessor post;
  Detection detection;
  StageTimings sum;
  double lines = 0, points = 0;
  size_t frame = 0;
  for (auto _ : state) {
    const size_t i = frame++ % frames.size();
    post.run(outputs[i], inputs[i], letterbox, detection);
    sum.decode_link_ms += detection.timings.decode_link_ms;
    sum.mask_ms += detection.timings.mask_ms;
    sum.cloud_ms += detection.timings.cloud_ms;
    lines += static_cast<double>(detection.lines.size());
    points += static_cast<double>(detection.clouds.riser.size() + detection.clouds.tread.size());
    benchmark::DoNotOptimize(detection.clouds.tread.points.data());
  }
  using benchmark::Counter;
  state.counters["decode_link_ms"] = Counter(sum.decode_link_ms, Counter::kAvgIterations);
  state.counters["mask_ms"] = Counter(sum.mask_ms, Counter::kAvgIterations);
  state.counters["cloud_ms"] = Counter(sum.cloud_ms, Counter::kAvgIterations);
  state.counters["lines"] = Counter(lines, Counter::kAvgIterations);
  state.counters["points"] = Counter(points, Counter::kAvgIterations);
  state.counters["frames"] = static_cast<double>(frames.size());
}
BENCHMARK(BM_Table4_PostProcessStages)->Unit(benchmark::kMillisecond)->Repetitions(5);

}  // namespace
}  // namespace stairnet
