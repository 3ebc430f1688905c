#pragma once

#include <cstdint>

#include "stairnet/synth/scene_parameters.hpp"
#include "stairnet/synth/seeded_random.hpp"

namespace stairnet {
namespace synth {

// Draws a random scene within `ranges`: flight, direction, room, camera (aimed roughly at the
// flight, so that most frames show stairs), materials, lighting, sensor noise and distractors.
// Deterministic: the same seed and ranges give the same parameters on any platform.
SceneParameters sampleScene(std::uint64_t seed, const PinholeIntrinsics& intrinsics,
                            const SceneRanges& ranges = {});

// A material of `kind` with random colours, pattern size and texture seed. The base kinds
// draw as the base sampler always has; the others are domain randomization's
// (sampleRandomizedMaterial, randomized_appearance.cpp).
MaterialSpec sampleMaterial(SeededRandom& random, MaterialKind kind);

}  // namespace synth
}  // namespace stairnet
