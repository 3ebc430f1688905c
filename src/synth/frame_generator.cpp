#include "stairnet/synth/frame_generator.hpp"

#include <algorithm>

#include "stairnet/synth/scene_sampler.hpp"
#include "stairnet/synth/seeded_random.hpp"

namespace stairnet {
namespace synth {

void FrameGenerator::generate(std::uint64_t seed, const PinholeIntrinsics& intrinsics,
                              SyntheticFrame& frame, const SceneRanges& ranges) {
  generate(sampleScene(seed, intrinsics, ranges), deriveSeed(seed, 0, 2), frame);
}

void FrameGenerator::generate(const SceneParameters& parameters, std::uint64_t noise_seed,
                              SyntheticFrame& frame) {
  const Eigen::Isometry3d stair_from_base = stairFromBase(parameters);
  render(parameters, stair_from_base * baseFromCamera(parameters.camera), stair_from_base.inverse(),
         noise_seed, frame);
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
  const Appearance& look = parameters.appearance;
  DepthSensorSettings depth = depth_settings;
  depth.noise_k = look.depth_noise_k;
  if (look.depth_artefacts.max_shadow_px >= 0) {
    depth.max_shadow_px = look.depth_artefacts.max_shadow_px;
  }
  depth.flying_pixels = std::max(depth.flying_pixels, look.depth_artefacts.flying_pixels);
  if (look.depth_artefacts.disparity_step_px > 0.0) {
    depth.disparity_step_px = look.depth_artefacts.disparity_step_px;
  }
  // The depth sensor looks at the noise-free image (dark patches), so it runs first.
  depth_sensor_.simulate(frame.clean_depth, frame.bgr, face_index_, scene_, frame.view, depth,
                         deriveSeed(noise_seed, 0, 3), frame.depth_mm);
  color_sensor_.applyBeforeNoise(frame.bgr, look.camera_effects);
  color_sensor_.apply(frame.bgr, look.blur_sigma, look.rgb_noise_sigma,
                      deriveSeed(noise_seed, 0, 4));
  color_sensor_.applyAfterNoise(frame.bgr, look.camera_effects);
}

}  // namespace synth
}  // namespace stairnet
