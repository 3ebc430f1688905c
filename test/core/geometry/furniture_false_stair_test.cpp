// Furniture the depth alone took for a stair (stairnet_stair_eval --depth-only --non-stair 1000,
// seeds 1 and 3) and the depth checks that refuse it, while real flights keep their steps.

#include <cstdint>

#include <gtest/gtest.h>

#include "generated_scene.hpp"
#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/non_stair_scenes.hpp"
#include "stairnet/synth/visible_steps.hpp"

namespace stairnet {
namespace {

// The evaluator's stream of non-stair scenes (non_stair_eval.cpp).
constexpr std::uint64_t kNonStairStream = 9;

StairEstimate depthEstimate(const synth::SyntheticFrame& frame,
                            const PinholeIntrinsics& intrinsics) {
  const SurfaceClouds none;
  StairObservation observation;
  observation.clouds = &none;
  observation.intrinsics = intrinsics;
  observation.target_from_camera = frame.world_from_camera;
  observation.gravity = -Eigen::Vector3d::UnitZ();
  observation.depth = &frame.depth_mm;
  StairModelParams params;
  params.surface_source = SurfaceSource::kDepth;
  StairModelFusion fusion(params);
  StairEstimate estimate;
  fusion.estimate(observation, estimate);
  return estimate;
}

StairEstimate nonStairDepthEstimate(std::uint64_t seed, int index) {
  const PinholeIntrinsics intrinsics = synth::d435iColorIntrinsics({640, 480});
  const synth::SceneParameters parameters = synth::sampleNonStairScene(
      synth::deriveSeed(seed, static_cast<std::uint64_t>(index), kNonStairStream), intrinsics);
  EXPECT_EQ(parameters.kind, synth::SceneKind::kFurniture);
  const Eigen::Isometry3d stair_from_base = synth::stairFromBase(parameters);
  synth::FrameGenerator generator;
  synth::SyntheticFrame frame;
  generator.render(parameters, stair_from_base * synth::baseFromCamera(parameters.camera),
                   stair_from_base.inverse(), synth::deriveSeed(parameters.seed, 0, 2), frame);
  return depthEstimate(frame, intrinsics);
}

TEST(FurnitureFalseStair, ASeatUnderItsArmIsNoFirstStep) {
  // Seed 1, scene 233: a sofa's seat (0.46 m) and its arm 0.18 m above it, seen as two level
  // treads a rise apart. One rise under the seat, in front of it, the rays pass down to the
  // floor: the seat is no first step (kFirstTreadAboveFloor).
  EXPECT_FALSE(nonStairDepthEstimate(1, 233).detected);
  // Seed 3, scene 505: a sofa's seat and arm again, 2.3 m away.
  EXPECT_FALSE(nonStairDepthEstimate(3, 505).detected);
}

TEST(FurnitureFalseStair, ATableTopBesideTheRobotIsNoLanding) {
  // Seed 3, scene 408: a table top seen from 2 m as the landing of a descent to the floor. Past
  // its near end, towards the robot, the rays pass down to the floor: the robot does not stand
  // on it (kLandingDropsTowardsRobot).
  EXPECT_FALSE(nonStairDepthEstimate(3, 408).detected);
}

TEST(FurnitureFalseStair, RealFlightsKeepTheirSteps) {
  // Scene 0 ascends with 9 visible steps from 1.1 m, scene 21 descends with 9 from its landing
  // (stairnet_stair_eval --seed 1): the floor before the first riser, the landing under the
  // camera.
  for (const int index : {0, 21}) {
    SCOPED_TRACE(index);
    const test::GeneratedScene scene(index);
    const StairEstimate estimate = depthEstimate(scene.frame, scene.intrinsics);
    ASSERT_TRUE(estimate.detected);
    EXPECT_EQ(estimate.step_count, static_cast<int>(synth::visibleSteps(scene.frame, 400).size()));
  }
}

}  // namespace
}  // namespace stairnet
