// DropOffDetector through StairModelFusion: descending flights seen from their landing so far
// back that only the landing's edge is in view (generated, D435i-like depth), with each surface
// source; scenes without a stair (no drop-off) and the drop-off estimate's fields.

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/non_stair_scenes.hpp"
#include "stairnet/synth/scene_sampler.hpp"
#include "stairnet/synth/seeded_random.hpp"
#include "stairnet/synth/visible_steps.hpp"

namespace stairnet {
namespace {

const PinholeIntrinsics kIntrinsics = synth::d435iColorIntrinsics({640, 480});

void render(const synth::SceneParameters& parameters, synth::SyntheticFrame& frame) {
  synth::FrameGenerator generator;
  const Eigen::Isometry3d stair_from_base = synth::stairFromBase(parameters);
  generator.render(parameters, stair_from_base * synth::baseFromCamera(parameters.camera),
                   stair_from_base.inverse(), synth::deriveSeed(parameters.seed, 0, 2), frame);
}

StairEstimate depthOnly(const synth::SyntheticFrame& frame, StairModelFusion& fusion) {
  const SurfaceClouds none;
  StairObservation observation;
  observation.clouds = &none;
  observation.intrinsics = kIntrinsics;
  observation.target_from_camera = frame.world_from_camera;
  observation.depth = &frame.depth_mm;
  StairEstimate estimate;
  fusion.estimate(observation, estimate);
  return estimate;
}

// Every source runs the drop-off from the depth: the network's masks show no step there.
class DropOffBySource : public ::testing::TestWithParam<SurfaceSource> {};

TEST_P(DropOffBySource, OnlyTheTopEdgeInViewIsADescendingDropOffAtTheEdge) {
  synth::SceneRanges far_descending;
  far_descending.probability_descending = 1.0;
  far_descending.min_distance = 2.0;
  far_descending.max_distance = 4.0;
  far_descending.max_descending_distance = 4.0;
  StairModelParams params;
  params.surface_source = GetParam();
  StairModelFusion fusion(params);
  int frames = 0, reported = 0, right = 0;
  for (std::uint64_t i = 0; i < 40; ++i) {
    synth::SyntheticFrame frame;
    render(synth::sampleScene(synth::deriveSeed(5, i, 11), kIntrinsics, far_descending), frame);
    // Only the top step (the landing) in view: its tread and its nosing line.
    if (synth::visibleSteps(frame, 400).size() != 1) continue;
    ++frames;
    const StairEstimate estimate = depthOnly(frame, fusion);
    const double distance = frame.parameters.camera.distance;
    if (!estimate.drop_off) continue;
    ++reported;
    right += std::abs(estimate.distance_to_first_step - distance) <= 0.05;
    EXPECT_TRUE(estimate.detected);
    EXPECT_EQ(estimate.step_count, 0);
    EXPECT_EQ(estimate.direction, StairDirection::kDescending);
    EXPECT_TRUE(estimate.steps.empty());
    EXPECT_EQ(estimate.source, EvidenceSource::kDepth);
    // The edge lies on the landing (the world's floor under the camera is z = 0).
    EXPECT_NEAR(estimate.drop_edge_start.z(), 0.0, 0.05);
    EXPECT_NEAR(estimate.drop_edge_end.z(), 0.0, 0.05);
    // Seen past the edge: a tread below or the lower floor, no more than the flight's height.
    if (std::isfinite(estimate.drop_height)) {
      const synth::StairShape& shape = frame.geometry.shape;
      EXPECT_GT(estimate.drop_height, 0.5 * shape.rise);
      EXPECT_LT(estimate.drop_height, shape.step_count * shape.rise + 0.05);
    }
  }
  std::printf("drop-offs: %d reported, %d with the edge within 5 cm, of %d top-edge frames\n",
              reported, right, frames);
  // Measured (seed 5): 36 of 37 frames right with every source.
  ASSERT_GE(frames, 10);
  EXPECT_GE(right, 0.9 * frames);
}

INSTANTIATE_TEST_SUITE_P(Sources, DropOffBySource,
                         ::testing::Values(SurfaceSource::kDepth, SurfaceSource::kNetwork,
                                           SurfaceSource::kFused));

TEST(DropOff, FloorsAndFurnitureAreNoDropOffs) {
  StairModelFusion fusion;
  int drop_offs = 0, stairs = 0;
  for (std::uint64_t i = 0; i < 30; ++i) {
    synth::SyntheticFrame frame;
    render(synth::sampleNonStairScene(synth::deriveSeed(5, i, 9), kIntrinsics), frame);
    const StairEstimate estimate = depthOnly(frame, fusion);
    drop_offs += estimate.drop_off;
    stairs += estimate.detected && estimate.step_count > 0;
    if (estimate.detected) {
      std::printf("non-stair scene %d (%s): %s, %d steps\n", static_cast<int>(i),
                  synth::sceneKindName(frame.parameters.kind),
                  estimate.drop_off ? "drop-off" : "stair", estimate.step_count);
    }
  }
  EXPECT_LE(drop_offs, 1);  // measured: none
  EXPECT_LE(stairs, 3);
}

}  // namespace
}  // namespace stairnet
