#pragma once

// Pass 7 of the stair model: candidate steps -> the flight (its steps in climbing order).

#include <vector>

#include "stairnet/geometry/stair_model.hpp"
#include "types.hpp"

namespace stairnet {
namespace stair_passes {

// The flight: the longest chain of plausible neighbours (rise and run within the params' limits,
// overlapping sideways) among `steps` (height order); ties go to the chain nearer the camera
// (camera_x: the camera's stair-frame x), then to the one with more surface points. End steps
// whose rise or run is far from the others', or that are far narrower than the flight, are
// trimmed off. Empty when `steps` is.
std::vector<StepBuild> chainFlight(const StairModelParams& params,
                                   const std::vector<StepBuild>& steps,
                                   const MeasuredSurfaces& surfaces, double camera_x);

}  // namespace stair_passes
}  // namespace stairnet
