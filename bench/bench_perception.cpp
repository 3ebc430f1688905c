// One frame through StairPerception, the node's whole per-frame chain: a generated 640x480
// D435i-like frame (the ascending flight of bench_geometry.cpp) with the demo model, and with
// the ground-truth masks as the detection (no network: lines' 3D endpoints, the stair model,
// footholds, tracker; the detection is copied into the result each frame, which is timed too).
// The per-stage times are counters.

#include <benchmark/benchmark.h>

#include <exception>
#include <string>

#include "demo_model.hpp"
#include "stairnet/stair_perception.hpp"
#include "stairnet/synth/frame_generator.hpp"

namespace stairnet {
namespace {

constexpr std::uint64_t kAscendingSeed = 2913390225u;

struct PerceptionFixture {
  synth::SyntheticFrame frame;
  FrameInput input;
  FramePose pose;

  PerceptionFixture() {
    const PinholeIntrinsics intrinsics = synth::d435iColorIntrinsics({640, 480});
    synth::FrameGenerator().generate(kAscendingSeed, intrinsics, frame);
    input.image = frame.bgr;
    input.order = ColorOrder::kBGR;
    input.depth = frame.depth_mm;
    input.depth_intrinsics = intrinsics;
    pose.target_from_camera = frame.world_from_camera;
    pose.gravity = -Eigen::Vector3d::UnitZ();
    pose.fixed_from_target = Eigen::Isometry3d::Identity();
  }
};

// Every stage once per frame (mean over the iterations), the frame's time advancing 1/30 s.
template <typename Process>
void runFrames(benchmark::State& state, PerceptionFixture& fixture, Process process) {
  process();  // warm the buffers
  PerceptionTimings sum;
  int steps = 0;
  for (auto _ : state) {
    fixture.pose.time += 1.0 / 30.0;
    const FrameResult& result = process();
    benchmark::DoNotOptimize(result.stair.mean_rise);
    const PerceptionTimings& t = result.timings;
    sum.network.inference_ms += t.network.inference_ms;
    sum.network.total_ms += t.network.total_ms;
    sum.stair_model_ms += t.stair_model_ms;
    sum.footholds_ms += t.footholds_ms;
    sum.tracking_ms += t.tracking_ms;
    steps = result.stair.step_count;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["inference_ms"] = sum.network.inference_ms / n;
  state.counters["network_post_ms"] = (sum.network.total_ms - sum.network.inference_ms) / n;
  state.counters["stair_model_ms"] = sum.stair_model_ms / n;
  state.counters["footholds_ms"] = sum.footholds_ms / n;
  state.counters["tracking_ms"] = sum.tracking_ms / n;
  state.counters["steps"] = steps;
}

void BM_StairPerception640x480(benchmark::State& state) {
  PerceptionFixture fixture;
  ModelOptions model;
  model.path = bench::demoModelPath();
  std::unique_ptr<StairPerception> perception;
  try {
    perception = std::make_unique<StairPerception>(model, StairPerceptionParams());
  } catch (const std::exception& error) {
    state.SkipWithError((std::string("demo model unavailable: ") + error.what()).c_str());
    for (auto _ : state) {
    }
    return;
  }
  runFrames(state, fixture, [&]() -> const FrameResult& {
    return perception->process(fixture.input, fixture.pose);
  });
}
BENCHMARK(BM_StairPerception640x480)->Unit(benchmark::kMillisecond);

void BM_StairPerception640x480TruthMasks(benchmark::State& state) {
  PerceptionFixture fixture;
  Detection detection;
  CloudParams cloud;
  cloud.with_color = false;
  SurfaceCloudBuilder(cloud).build(fixture.frame.class_mask, fixture.frame.depth_mm,
                                   fixture.input.depth_intrinsics, cv::Mat(), ColorOrder::kBGR,
                                   detection.clouds);
  StairPerception perception{StairPerceptionParams()};
  runFrames(state, fixture, [&]() -> const FrameResult& {
    return perception.processDetection(detection, fixture.input, fixture.pose);
  });
}
BENCHMARK(BM_StairPerception640x480TruthMasks)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stairnet
