#pragma once

// Pass 5 of the stair model: measured treads and risers -> candidate steps (height, nosing,
// lateral extent).

#include <vector>

#include "stairnet/geometry/stair_model.hpp"
#include "types.hpp"

namespace stairnet {
namespace stair_passes {

// A riser belongs to the tread whose front edge sits on its top (greedy, best pairs first).
// Every such pair is a step, and so is a tread alone whose front is a nosing (seen, and where
// the observation has depth, not the floor's mask edge), or a riser alone whose top was seen
// (or cut by the image border within a few centimetres of a typical riser's height). Steps
// into `steps` (cleared first), in height order.
void pairSteps(const StairModelParams& params, const StairObservation& observation,
               const Axes& axes, const MeasuredSurfaces& surfaces, std::vector<StepBuild>& steps);

}  // namespace stair_passes
}  // namespace stairnet
