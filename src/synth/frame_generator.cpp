#include "stairnet/synth/frame_generator.hpp"

#include "stairnet/synth/scene_sampler.hpp"
#include "stairnet/synth/seeded_random.hpp"

namespace stairnet {
namespace synth {

void FrameGenerator::generate(std::uint64_t seed, const PinholeIntrinsics& intrinsics,
                              SyntheticFrame& frame, const SceneRanges& ranges) {
  const SceneParameters parameters = sampleScene(seed, intrinsics, ranges);
  const Eigen::Isometry3d stair_from_base = stairFromBase(parameters);
  render(parameters, stair_from_base * baseFromCamera(parameters.camera), stair_from_base.inverse(),
         deriveSeed(seed, 0, 2), frame);
}

void FrameGenerator::render(const SceneParameters& parameters,
                            const Eigen::Isometry3d& stair_from_camera,
                            const Eigen::Isometry3d& world_from_stair, std::uint64_t noise_seed,
                            SyntheticFrame& frame) {
  frame.parameters = parameters;
  frame.view.intrinsics = parameters.intrinsics;
  frame.view.stair_from_camera = stair_from_camera;
  frame.world_from_camera = world_from_stair * stair_from_camera;

  buildScene(parameters, world_from_stair, scene_);
  frame.geometry = scene_.geometry;
  rasterizer_.render(scene_, frame.view, frame.clean_depth, face_index_);
  labelPixels(scene_, face_index_, frame.class_mask, frame.step_mask);
  shader_.shade(scene_, frame.view, parameters.appearance, frame.clean_depth, face_index_,
                frame.bgr);
  extractVisibleLines(frame.geometry, frame.view, frame.clean_depth, frame.step_mask, line_settings,
                      frame.lines);

  if (!sensor_effects) {
    frame.clean_depth.convertTo(frame.depth_mm, CV_16U, 1000.0);
    return;
  }
  DepthSensorSettings depth = depth_settings;
  depth.noise_k = parameters.appearance.depth_noise_k;
  // The depth sensor looks at the noise-free image (dark patches), so it runs first.
  depth_sensor_.simulate(frame.clean_depth, frame.bgr, face_index_, scene_, frame.view, depth,
                         deriveSeed(noise_seed, 0, 3), frame.depth_mm);
  color_sensor_.apply(frame.bgr, parameters.appearance.blur_sigma,
                      parameters.appearance.rgb_noise_sigma, deriveSeed(noise_seed, 0, 4));
}

}  // namespace synth
}  // namespace stairnet
