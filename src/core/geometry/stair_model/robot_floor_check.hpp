#pragma once

// Where a flight meets the floor the robot stands on: seen from below, that floor lies one rise
// under the first tread, in front of it; seen from above, the robot stands on the landing, which
// goes on towards it. Furniture a rise apart (a seat and its arm, a box on a bed's side, a
// table top beside the robot) stands higher above the floor than that.

#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/geometry/stair_model.hpp"

namespace stairnet {
namespace stair_passes {

// Ascending: true when the depth in front of the first step, one rise (the flight's mean) under
// its tread, shows the rays passing below that floor: the first "tread" stands higher above the
// floor than a rise. observation.depth may be empty (then false).
bool firstTreadAboveFloor(const StairObservation& observation, const StairEstimate& estimate);

// Descending: true when the depth just past the landing's seen end, towards the robot, shows the
// rays passing below the landing's level: the surface the robot would stand on drops there (a
// seat, a bed or a table top beside the robot, the floor between them). False where the landing
// runs out of the view or its end shows no depth.
bool landingDropsTowardsRobot(const StairObservation& observation, const StairEstimate& estimate);

}  // namespace stair_passes
}  // namespace stairnet
