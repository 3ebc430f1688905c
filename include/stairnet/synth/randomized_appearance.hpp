#pragma once

#include "stairnet/synth/domain_randomization.hpp"
#include "stairnet/synth/scene_parameters.hpp"
#include "stairnet/synth/seeded_random.hpp"

namespace stairnet {
namespace synth {

// Colours and pattern sizes of the kinds only domain randomization draws (granite, terrazzo,
// grating, rubber, grass, stripes, marble, brick); material.kind and seed are already set.
void sampleRandomizedMaterial(SeededRandom& random, MaterialSpec& material);

// A randomized scene's materials (the style's material set; nosing strips, edge trims, wear),
// light (the style's lighting set; sun with shadows) and colour camera effects. `outdoor`:
// sky for a ceiling, grass and paving for floors, sun more often.
void sampleRandomizedAppearance(SeededRandom& random, const DomainRandomization& style,
                                bool outdoor, Appearance& look);

// Depth artefacts of a randomized scene (DomainRandomization's depth fields).
void sampleDepthArtefacts(SeededRandom& random, const DomainRandomization& style, Appearance& look);

}  // namespace synth
}  // namespace stairnet
