#pragma once

// Pass 8 of the stair model: the flight -> the StairEstimate (pose, steps in walking order,
// rises, runs, widths and their uncertainties, detection and confidence).

#include <vector>

#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/geometry/stair_model.hpp"
#include "types.hpp"

namespace stairnet {
namespace stair_passes {

// Fills `estimate` from the non-empty `flight` (climbing order) in the stair frame `axes`
// (sign: ClimbingAxis::sign; camera_x: the camera's stair-frame x). A flight of one step is a
// stair only when its riser shows a plausible rise and it is not too narrow; otherwise the
// estimate is cleared (keeping gravity_aligned).
void measureFlight(const StairModelParams& params, const Axes& axes, int sign, double camera_x,
                   const MeasuredSurfaces& surfaces, const std::vector<StepBuild>& flight,
                   bool gravity_aligned, StairEstimate& estimate);

}  // namespace stair_passes
}  // namespace stairnet
