// Furniture the depth alone (stairnet_stair_eval --depth-only --non-stair 1000, seeds 1 and 3)
// or the demo model took for a stair and the depth checks that refuse it, while real flights
// keep their steps.

#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "generated_scene.hpp"
#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/pipeline.hpp"
#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/non_stair_scenes.hpp"
#include "stairnet/synth/visible_steps.hpp"

namespace stairnet {
namespace {

// The evaluator's stream of non-stair scenes (non_stair_eval.cpp).
constexpr std::uint64_t kNonStairStream = 9;
const std::string kDemoModel = std::string(STAIRNET_SOURCE_DIR) + "/models/stairnet_v3_demo.onnx";

// The stair `source` builds from the frame's depth and these masks' clouds (and lines).
StairEstimate estimateFrom(const synth::SyntheticFrame& frame, const PinholeIntrinsics& intrinsics,
                           SurfaceSource source, const Detection& masks) {
  StairObservation observation;
  observation.clouds = &masks.clouds;
  observation.lines = &masks.lines;
  observation.line_image_size = frame.bgr.size();
  observation.intrinsics = intrinsics;
  observation.target_from_camera = frame.world_from_camera;
  observation.gravity = -Eigen::Vector3d::UnitZ();
  observation.depth = &frame.depth_mm;
  StairModelParams params;
  params.surface_source = source;
  StairModelFusion fusion(params);
  StairEstimate estimate;
  fusion.estimate(observation, estimate);
  return estimate;
}

StairEstimate depthEstimate(const synth::SyntheticFrame& frame,
                            const PinholeIntrinsics& intrinsics) {
  return estimateFrom(frame, intrinsics, SurfaceSource::kDepth, Detection());
}

// The network source's stair from the demo model's masks and lines.
StairEstimate networkEstimate(const synth::SyntheticFrame& frame,
                              const PinholeIntrinsics& intrinsics) {
  PipelineConfig config;
  config.model.path = kDemoModel;
  Pipeline pipeline(config);
  FrameInput input{frame.bgr, ColorOrder::kBGR, frame.depth_mm, intrinsics};
  Detection detection;
  pipeline.process(input, detection);
  return estimateFrom(frame, intrinsics, SurfaceSource::kNetwork, detection);
}

synth::SyntheticFrame nonStairFrame(std::uint64_t seed, int index,
                                    const PinholeIntrinsics& intrinsics) {
  const synth::SceneParameters parameters = synth::sampleNonStairScene(
      synth::deriveSeed(seed, static_cast<std::uint64_t>(index), kNonStairStream), intrinsics);
  EXPECT_EQ(parameters.kind, synth::SceneKind::kFurniture);
  const Eigen::Isometry3d stair_from_base = synth::stairFromBase(parameters);
  synth::FrameGenerator generator;
  synth::SyntheticFrame frame;
  generator.render(parameters, stair_from_base * synth::baseFromCamera(parameters.camera),
                   stair_from_base.inverse(), synth::deriveSeed(parameters.seed, 0, 2), frame);
  return frame;
}

StairEstimate nonStairDepthEstimate(std::uint64_t seed, int index) {
  const PinholeIntrinsics intrinsics = synth::d435iColorIntrinsics({640, 480});
  return depthEstimate(nonStairFrame(seed, index, intrinsics), intrinsics);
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

TEST(FurnitureFalseStair, ATableTopAtTheImagesBottomIsNoLanding) {
  // Seed 7, scene 148: the demo model labels two table tops and the floor as three treads of a
  // descent 3.1 m ahead. The near table top, its landing, ends 0.55 m ahead; 0.2 m past that,
  // towards the robot, 11 of the 15 probed points lie below the image, and the 4 in view show the
  // rays passing down to the floor (kLandingDropsTowardsRobot decides on the samples in view).
  const PinholeIntrinsics intrinsics = synth::d435iColorIntrinsics({640, 480});
  const StairEstimate estimate = networkEstimate(nonStairFrame(7, 148, intrinsics), intrinsics);
  EXPECT_FALSE(estimate.detected && estimate.step_count > 0);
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
