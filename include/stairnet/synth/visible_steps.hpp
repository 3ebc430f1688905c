#pragma once

#include <vector>

#include "stairnet/synth/frame_generator.hpp"

namespace stairnet {
namespace synth {

// The steps of a generated frame that a step count should find (1 = lowest, ascending order): a
// piece of the step's nosing line is in the image, and its tread or its riser covers at least
// min_pixels pixels with valid depth (the stair model needs one surface of
// StairModelParams::min_surface_pixels to place a step; a tread and a riser of 250 pixels each
// are not enough).
std::vector<int> visibleSteps(const SyntheticFrame& frame, int min_pixels);

}  // namespace synth
}  // namespace stairnet
