#pragma once

// Scene `index` of the stair evaluator's default scene set (stairnet_stair_eval --seed 1): the
// generated 640x480 frame with its ground-truth masks as clouds and an observation of them in
// the generator's world frame (z up), as the evaluator builds it.

#include <cstdint>

#include "stairnet/geometry/stair_model.hpp"
#include "stairnet/surface_cloud.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/seeded_random.hpp"

namespace stairnet {
namespace test {

struct GeneratedScene {
  PinholeIntrinsics intrinsics = synth::d435iColorIntrinsics({640, 480});
  synth::SyntheticFrame frame;
  SurfaceClouds clouds;

  explicit GeneratedScene(int index) {
    synth::FrameGenerator generator;
    generator.generate(synth::deriveSeed(1, static_cast<std::uint64_t>(index)), intrinsics, frame);
    CloudParams cloud_params;
    cloud_params.with_color = false;
    SurfaceCloudBuilder(cloud_params)
        .build(frame.class_mask, frame.depth_mm, intrinsics, cv::Mat(), ColorOrder::kBGR, clouds);
  }

  // The masks' clouds; with_depth: the depth image too (the floor test, the flight extension).
  StairObservation observation(bool with_depth) const {
    StairObservation observation;
    observation.clouds = &clouds;
    observation.intrinsics = intrinsics;
    observation.target_from_camera = frame.world_from_camera;
    observation.depth = with_depth ? &frame.depth_mm : nullptr;
    return observation;
  }
};

}  // namespace test
}  // namespace stairnet
