// The 3D stair model on realistic clouds: a generated 640x480 D435i-like frame (ground-truth
// masks, noisy depth), clouds built once, then only the geometry stage is timed.

#include <vector>

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "stairnet/class_mask.hpp"
#include "stairnet/geometry/depth_surface_classifier.hpp"
#include "stairnet/geometry/foothold_depth_check.hpp"
#include "stairnet/geometry/footholds.hpp"
#include "stairnet/geometry/stair_model.hpp"
#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/geometry/stair_surface_filter.hpp"
#include "stairnet/surface_cloud.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/scene_parameters.hpp"

namespace stairnet {
namespace {

// Two typical views from the accuracy evaluation's scene set (stairnet_stair_eval --seed 1):
// an ascending flight of 8 visible steps 1.9 m ahead and a descending one of 8 steps seen from
// its landing.
constexpr std::uint64_t kAscendingSeed = 2913390225u;
constexpr std::uint64_t kDescendingSeed = 990302269u;

struct GeometryFixture {
  synth::SyntheticFrame frame;
  SurfaceClouds clouds;
  StairObservation observation;

  // swap_classes: the masks' riser and tread swapped, the network's worst labelling (every
  // point contradicts its depth), for the depth-based class correction's full cost.
  GeometryFixture(int stride, bool descending, bool swap_classes = false) {
    const PinholeIntrinsics intrinsics = synth::d435iColorIntrinsics({640, 480});
    synth::FrameGenerator generator;
    generator.generate(descending ? kDescendingSeed : kAscendingSeed, intrinsics, frame);
    if (swap_classes) {
      frame.class_mask.forEach<std::uint8_t>([](std::uint8_t& label, const int*) {
        if (label == kRiser) {
          label = kTread;
        } else if (label == kTread) {
          label = kRiser;
        }
      });
    }
    CloudParams cloud_params;
    cloud_params.stride = stride;
    cloud_params.with_color = false;
    SurfaceCloudBuilder(cloud_params)
        .build(frame.class_mask, frame.depth_mm, intrinsics, cv::Mat(), ColorOrder::kBGR, clouds);
    observation.clouds = &clouds;
    observation.intrinsics = intrinsics;
    observation.target_from_camera = frame.world_from_camera;
    observation.depth = &frame.depth_mm;
  }
};

void runStairModel(benchmark::State& state, bool descending, bool relabel = true,
                   bool swap_classes = false) {
  const int stride = static_cast<int>(state.range(0));
  GeometryFixture fixture(stride, descending, swap_classes);
  StairModelParams params;
  params.relabel_by_depth = relabel;
  StairModelEstimator estimator(params);
  StairEstimate estimate;
  estimator.estimate(fixture.observation, estimate);  // warm the buffers
  double segment_ms = 0.0, model_ms = 0.0;
  for (auto _ : state) {
    estimator.estimate(fixture.observation, estimate);
    benchmark::DoNotOptimize(estimate.mean_rise);
    segment_ms += estimator.debug().segment_ms;
    model_ms += estimator.debug().model_ms;
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["segment_ms"] = segment_ms / iterations;
  state.counters["model_ms"] = model_ms / iterations;
  state.counters["points"] =
      static_cast<double>(fixture.clouds.tread.size() + fixture.clouds.riser.size());
  state.counters["steps"] = estimate.step_count;
}

void BM_StairModel640x480(benchmark::State& state) { runStairModel(state, false); }
BENCHMARK(BM_StairModel640x480)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_StairModel640x480Descending(benchmark::State& state) { runStairModel(state, true); }
BENCHMARK(BM_StairModel640x480Descending)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The node's default model: the network's surfaces and the depth surface classifier's fused
// (StairModelFusion, surface_source fused: classifier, depth clouds at stride 2 and both
// estimates), against BM_StairModel640x480's network surfaces alone.
void BM_StairModel640x480Fused(benchmark::State& state) {
  GeometryFixture fixture(static_cast<int>(state.range(0)), false);
  // Gravity known (as the node has it from tf or the IMU): without it there is no depth stair.
  fixture.observation.gravity = -Eigen::Vector3d::UnitZ();
  fixture.observation.gravity_aligned = true;
  StairModelParams params;
  params.surface_source = SurfaceSource::kFused;
  StairModelFusion fusion(params);
  StairEstimate estimate;
  fusion.estimate(fixture.observation, estimate);  // warm the buffers
  for (auto _ : state) {
    fusion.estimate(fixture.observation, estimate);
    benchmark::DoNotOptimize(estimate.mean_rise);
  }
  state.counters["steps"] = estimate.step_count;
  state.counters["depth_steps"] = fusion.depthEstimate().step_count;
}
BENCHMARK(BM_StairModel640x480Fused)->Arg(1)->Unit(benchmark::kMillisecond);

// The depth-based class correction (relabel_by_depth): off, where it finds nothing to move
// (the masks above are right), and where every point must move (riser and tread swapped).
void BM_StairModel640x480NoRelabel(benchmark::State& state) { runStairModel(state, false, false); }
BENCHMARK(BM_StairModel640x480NoRelabel)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_StairModel640x480SwappedClasses(benchmark::State& state) {
  runStairModel(state, false, true, true);
}
BENCHMARK(BM_StairModel640x480SwappedClasses)->Arg(1)->Unit(benchmark::kMillisecond);

// Footholds from the frame's estimate (arg 0 the ascending view, 1 the descending one): the
// margins alone (computeFootholds), then also checked against the depth image
// (checkFootholdsAgainstDepth), the node's per-frame cost after the stair model.
void runFootholds(benchmark::State& state, bool depth_check) {
  const GeometryFixture fixture(1, state.range(0) == 1);
  StairModelEstimator estimator;
  StairEstimate estimate;
  estimator.estimate(fixture.observation, estimate);
  FootholdDepthView view;
  view.depth = &fixture.frame.depth_mm;
  view.intrinsics = fixture.observation.intrinsics;
  view.frame_from_camera = fixture.frame.world_from_camera;
  const FootholdParams params;
  std::vector<Foothold> footholds;
  for (auto _ : state) {
    computeFootholds(estimate, params, footholds);
    if (depth_check) checkFootholdsAgainstDepth(estimate, params, view, footholds);
    benchmark::DoNotOptimize(footholds.data());
  }
  int usable = 0;
  for (const Foothold& foothold : footholds) usable += foothold.usable();
  state.counters["steps"] = static_cast<double>(footholds.size());
  state.counters["usable"] = usable;
}

void BM_Footholds640x480(benchmark::State& state) { runFootholds(state, false); }
BENCHMARK(BM_Footholds640x480)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_Footholds640x480DepthCheck(benchmark::State& state) { runFootholds(state, true); }
BENCHMARK(BM_Footholds640x480DepthCheck)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The depth surface classifier over a whole 640x480 depth image (no masks needed): arg 0 the
// ascending view, 1 the descending one.
void BM_DepthSurfaceClassifier640x480(benchmark::State& state) {
  const GeometryFixture fixture(1, state.range(0) == 1);
  const Eigen::Vector3d up =
      fixture.frame.world_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  DepthSurfaceClassifier classifier;
  cv::Mat labels;
  classifier.classify(fixture.frame.depth_mm, fixture.observation.intrinsics, up, labels);
  for (auto _ : state) {
    classifier.classify(fixture.frame.depth_mm, fixture.observation.intrinsics, up, labels);
    benchmark::DoNotOptimize(labels.data);
  }
  state.counters["tread_px"] = classifier.treadPixels();
  state.counters["riser_px"] = classifier.riserPixels();
}
BENCHMARK(BM_DepthSurfaceClassifier640x480)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The cloud filter after the model (the node's filter_clouds): every riser/tread point checked
// against the frame's stair surfaces. Each iteration filters a fresh copy of the clouds (the
// copy is not timed).
void BM_StairSurfaceFilter640x480(benchmark::State& state) {
  GeometryFixture fixture(static_cast<int>(state.range(0)), false);
  StairModelEstimator estimator;
  StairEstimate estimate;
  estimator.estimate(fixture.observation, estimate);
  StairSurfaceFilter filter;
  SurfaceClouds clouds = fixture.clouds;
  filter.apply(estimate, fixture.observation.target_from_camera, clouds);  // warm the buffers
  for (auto _ : state) {
    state.PauseTiming();
    clouds = fixture.clouds;
    state.ResumeTiming();
    filter.apply(estimate, fixture.observation.target_from_camera, clouds);
    benchmark::DoNotOptimize(clouds.tread.size());
  }
  state.counters["points_in"] =
      static_cast<double>(fixture.clouds.tread.size() + fixture.clouds.riser.size());
  state.counters["points_out"] = static_cast<double>(clouds.tread.size() + clouds.riser.size());
}
BENCHMARK(BM_StairSurfaceFilter640x480)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stairnet
