#include "non_stair_eval.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/non_stair_scenes.hpp"
#include "stairnet/synth/scene_sampler.hpp"
#include "stairnet/synth/seeded_random.hpp"
#include "stairnet/synth/visible_steps.hpp"

namespace stairnet {
namespace eval {
namespace {

constexpr std::uint64_t kNonStairStream = 9;
constexpr std::uint64_t kSingleStepStream = 10;
constexpr std::uint64_t kTopEdgeStream = 11;

void renderScene(const synth::SceneParameters& parameters, synth::FrameGenerator& generator,
                 synth::SyntheticFrame& frame) {
  const Eigen::Isometry3d stair_from_base = synth::stairFromBase(parameters);
  generator.render(parameters, stair_from_base * synth::baseFromCamera(parameters.camera),
                   stair_from_base.inverse(), synth::deriveSeed(parameters.seed, 0, 2), frame);
}

// The estimate of each source for one rendered frame.
template <typename Score>
void scoreSources(const synth::SyntheticFrame& frame, const PinholeIntrinsics& intrinsics,
                  Pipeline* pipeline, std::vector<std::unique_ptr<StairModelFusion>>& fusions,
                  Detection& detection, NonStairResults& results, const Score& score) {
  const SurfaceClouds no_clouds;
  StairObservation observation;
  observation.intrinsics = intrinsics;
  observation.target_from_camera = frame.world_from_camera;
  observation.gravity = -Eigen::Vector3d::UnitZ();
  observation.depth = &frame.depth_mm;
  observation.clouds = &no_clouds;
  if (pipeline)
    runNetwork(*pipeline, frame.bgr, frame.depth_mm, intrinsics, detection, observation);
  StairEstimate estimate;
  for (std::size_t s = 0; s < fusions.size(); ++s) {
    const bool needs_network = kEvaluatedSources[s] != SurfaceSource::kDepth;
    results.evaluated[s] = pipeline || !needs_network;
    if (!results.evaluated[s]) continue;
    fusions[s]->estimate(observation, estimate);
    score(s, estimate);
  }
}

// One line per stair found where there is none (or a single step missed): its steps' rise,
// run, width and surfaces, to look at with --verbose.
void printEstimate(const char* what, int index, const char* kind, std::size_t source,
                   const StairEstimate& estimate) {
  std::printf("%s %3d %-9s %-7s: %s\n", what, index, kind,
              surfaceSourceName(kEvaluatedSources[source]), describeSteps(estimate).c_str());
}

// The camera and the boxes of a scene with a false stair (stair frame), to tell with --verbose
// which piece the stair came from.
void printSceneLayout(const synth::SceneParameters& parameters) {
  const synth::CameraPlacement& camera = parameters.camera;
  std::printf("  camera: height %.2f pitch %.1f yaw %.1f at x %.2f y %.2f\n", camera.height,
              camera.pitch_deg, camera.yaw_deg, -camera.distance, camera.lateral);
  for (const synth::BoxSpec& box : parameters.distractors.furniture) {
    std::printf("  box at x %.2f y %.2f, %.2f x %.2f x %.2f high, yaw %.0f deg\n",
                box.bottom_center.x(), box.bottom_center.y(), box.size.x(), box.size.y(),
                box.size.z(), box.yaw_deg);
  }
}

}  // namespace

std::string describeSteps(const StairEstimate& estimate) {
  char buffer[384];
  std::snprintf(buffer, sizeof buffer, "%s %d steps dist %.2f",
                estimate.detected ? stairDirectionName(estimate.direction) : "none",
                estimate.step_count, estimate.distance_to_first_step);
  std::string text = buffer;
  for (const StairStepEstimate& step : estimate.steps) {
    std::snprintf(buffer, sizeof buffer,
                  " | rise %.3f run %.3f width %.2f %s%s [tread tilt %.1f deg %d pts, riser tilt "
                  "%.1f deg %d pts height %.3f, seen %.2f m past the nosing%s%s%s]",
                  step.rise, step.run, step.width, step.has_tread ? "T" : "",
                  step.has_riser ? "R" : "", step.tread_tilt_deg, step.tread_point_count,
                  step.riser_tilt_deg, step.riser_point_count, step.riser_height,
                  step.visible_depth, step.back_at_border ? " to the border" : "",
                  step.start_side_at_border ? ", start side at the border" : "",
                  step.end_side_at_border ? ", end side at the border" : "");
    text += buffer;
  }
  return text;
}

void runNetwork(Pipeline& pipeline, const cv::Mat& bgr, const cv::Mat& depth,
                const PinholeIntrinsics& intrinsics, Detection& detection,
                StairObservation& observation) {
  FrameInput input;
  input.image = bgr;
  input.order = ColorOrder::kBGR;
  input.depth = depth;
  input.depth_intrinsics = intrinsics;
  pipeline.process(input, detection);
  observation.clouds = &detection.clouds;
  observation.lines = &detection.lines;
  observation.line_image_size = bgr.size();
}

NonStairResults evaluateNonStairScenes(unsigned long long seed, int non_stair_count,
                                       int single_step_count, int top_edge_count,
                                       Pipeline* pipeline,
                                       std::vector<std::unique_ptr<StairModelFusion>>& fusions,
                                       bool verbose) {
  NonStairResults results;
  const PinholeIntrinsics intrinsics = synth::d435iColorIntrinsics({640, 480});
  synth::FrameGenerator generator;
  synth::SyntheticFrame frame;
  Detection detection;
  for (int i = 0; i < non_stair_count; ++i) {
    const std::uint64_t scene_seed =
        synth::deriveSeed(seed, static_cast<std::uint64_t>(i), kNonStairStream);
    const synth::SceneParameters parameters = synth::sampleNonStairScene(scene_seed, intrinsics);
    const auto kind = static_cast<std::size_t>(parameters.kind);
    renderScene(parameters, generator, frame);
    ++results.non_stair_scenes;
    ++results.scenes_by_kind[kind];
    scoreSources(frame, intrinsics, pipeline, fusions, detection, results,
                 [&](std::size_t s, const StairEstimate& estimate) {
                   const bool false_stair = estimate.detected && estimate.step_count >= 1;
                   results.false_stairs[s] += false_stair;
                   results.false_stairs_by_kind[s][kind] += false_stair;
                   if (verbose && false_stair) {
                     printEstimate("false stair", i, synth::sceneKindName(parameters.kind), s,
                                   estimate);
                     printSceneLayout(parameters);
                   }
                   results.false_drop_offs[s] += estimate.detected && estimate.drop_off;
                 });
  }
  for (int i = 0; i < single_step_count; ++i) {
    const std::uint64_t scene_seed =
        synth::deriveSeed(seed, static_cast<std::uint64_t>(i), kSingleStepStream);
    renderScene(synth::sampleSingleStepScene(scene_seed, intrinsics), generator, frame);
    ++results.single_step_scenes;
    scoreSources(frame, intrinsics, pipeline, fusions, detection, results,
                 [&](std::size_t s, const StairEstimate& estimate) {
                   const bool found = estimate.detected && estimate.step_count == 1;
                   results.single_found[s] += found;
                   if (verbose) {
                     printEstimate("single step", i, found ? "found" : "missed", s, estimate);
                   }
                 });
  }
  synth::SceneRanges far_descending;
  far_descending.probability_descending = 1.0;
  far_descending.min_distance = 2.0;
  far_descending.max_distance = 4.0;
  far_descending.max_descending_distance = 4.0;
  for (int i = 0; i < top_edge_count; ++i) {
    const std::uint64_t scene_seed =
        synth::deriveSeed(seed, static_cast<std::uint64_t>(i), kTopEdgeStream);
    renderScene(synth::sampleScene(scene_seed, intrinsics, far_descending), generator, frame);
    const std::vector<int> visible = synth::visibleSteps(frame, 400);
    if (visible.size() > 1) continue;
    if (visible.empty()) {
      ++results.no_edge_scenes;
      continue;
    }
    ++results.top_edge_scenes;
    const double distance = frame.parameters.camera.distance;
    scoreSources(frame, intrinsics, pipeline, fusions, detection, results,
                 [&](std::size_t s, const StairEstimate& estimate) {
                   const bool right = estimate.detected && estimate.drop_off &&
                                      estimate.direction == StairDirection::kDescending &&
                                      std::abs(estimate.distance_to_first_step - distance) <= 0.05;
                   results.drop_offs_right[s] += right;
                   if (verbose && !right) {
                     std::printf("top edge %3d at %.2f m, %s wrong: drop-off %d, %s\n", i, distance,
                                 surfaceSourceName(kEvaluatedSources[s]), estimate.drop_off,
                                 describeSteps(estimate).c_str());
                   }
                 });
  }
  return results;
}

void printTopEdgeResults(const NonStairResults& results) {
  for (std::size_t s = 0; s < kEvaluatedSources.size(); ++s) {
    if (!results.evaluated[s] || results.top_edge_scenes == 0) continue;
    std::printf(
        "drop-off %s: %.1f %% of %d far descending views showing only the top edge "
        "(descending, edge distance within 5 cm; %d more show no edge, not scored)\n",
        surfaceSourceName(kEvaluatedSources[s]),
        100.0 * results.drop_offs_right[s] / results.top_edge_scenes, results.top_edge_scenes,
        results.no_edge_scenes);
  }
}

void printNonStairResults(const NonStairResults& results) {
  const auto percent = [](int a, int b) { return b > 0 ? 100.0 * a / b : 0.0; };
  for (std::size_t s = 0; s < kEvaluatedSources.size(); ++s) {
    if (!results.evaluated[s]) continue;
    std::printf("false stairs %s: %.1f %% of %d non-stair scenes\n",
                surfaceSourceName(kEvaluatedSources[s]),
                percent(results.false_stairs[s], results.non_stair_scenes),
                results.non_stair_scenes);
  }
  // Which kinds of scene they come from.
  for (std::size_t s = 0; s < kEvaluatedSources.size(); ++s) {
    if (!results.evaluated[s] || results.false_stairs[s] == 0) continue;
    std::printf("  false stairs %s by scene kind:", surfaceSourceName(kEvaluatedSources[s]));
    for (std::size_t kind = 0; kind < results.scenes_by_kind.size(); ++kind) {
      if (results.scenes_by_kind[kind] == 0) continue;
      std::printf(" %s %d/%d", synth::sceneKindName(static_cast<synth::SceneKind>(kind)),
                  results.false_stairs_by_kind[s][kind], results.scenes_by_kind[kind]);
    }
    std::printf("\n");
  }
  for (std::size_t s = 0; s < kEvaluatedSources.size(); ++s) {
    if (!results.evaluated[s]) continue;
    std::printf("false drop-offs %s: %.1f %% of %d non-stair scenes\n",
                surfaceSourceName(kEvaluatedSources[s]),
                percent(results.false_drop_offs[s], results.non_stair_scenes),
                results.non_stair_scenes);
  }
  for (std::size_t s = 0; s < kEvaluatedSources.size(); ++s) {
    if (!results.evaluated[s]) continue;
    std::printf("single steps %s: %.1f %% of %d single-step scenes found as one-step stairs\n",
                surfaceSourceName(kEvaluatedSources[s]),
                percent(results.single_found[s], results.single_step_scenes),
                results.single_step_scenes);
  }
  printTopEdgeResults(results);
}

void writeNonStairJson(std::ostream& out, const NonStairResults& results) {
  out << "  \"non_stair\": {\"scenes\": " << results.non_stair_scenes
      << ", \"single_step_scenes\": " << results.single_step_scenes
      << ", \"top_edge_scenes\": " << results.top_edge_scenes
      << ", \"no_edge_scenes\": " << results.no_edge_scenes;
  for (std::size_t s = 0; s < kEvaluatedSources.size(); ++s) {
    if (!results.evaluated[s]) continue;
    const char* name = surfaceSourceName(kEvaluatedSources[s]);
    out << ", \"false_stairs_" << name << "\": " << results.false_stairs[s]
        << ", \"false_drop_offs_" << name << "\": " << results.false_drop_offs[s]
        << ", \"single_steps_found_" << name << "\": " << results.single_found[s]
        << ", \"drop_offs_right_" << name << "\": " << results.drop_offs_right[s];
  }
  out << "}";
}

}  // namespace eval
}  // namespace stairnet
