#pragma once

#include <cstdint>

#include "stairnet/synth/scene_parameters.hpp"

namespace stairnet {
namespace synth {

// A scene without a stair (ground truth "no stair"), for the false-positive figure: the kind
// cycles with the seed through floor, ramp (5-15 degrees), furniture (tables, beds, sofas,
// shelves, chairs, boxes, people's legs), a wall close ahead and a doorway; the room, materials
// (tiled, planked, carpeted floors; rugs), lighting and noise as sampleScene draws them.
SceneParameters sampleNonStairScene(std::uint64_t seed, const PinholeIntrinsics& intrinsics);

// A single step or curb (a flight of one step, 0.08-0.22 m high) seen from the floor before it:
// ground truth a one-step stair.
SceneParameters sampleSingleStepScene(std::uint64_t seed, const PinholeIntrinsics& intrinsics);
// The ranges sampleSingleStepScene draws from.
SceneRanges singleStepRanges();

}  // namespace synth
}  // namespace stairnet
