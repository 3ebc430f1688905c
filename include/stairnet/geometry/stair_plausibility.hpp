#pragma once

#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

struct StairModelParams;

// The geometric plausibility gate every stair estimate passes, whatever surfaces it was built
// from (the network's masks, the depth's classes or both): the masks claim a stair on ramps
// and furniture now and then, and the 3D model refuses one its own surfaces contradict.
enum class Implausibility {
  kNone = 0,
  // A one-step stair shows neither both its riser and its tread nor a plausible rise: a lone
  // vertical face (a wall's foot, a door jamb, a piece of furniture) is no curb.
  kIncompleteSingleStep,
  // A riser taller than the largest rise (flights of up to 3 steps): a wall, a bed's or a
  // sofa's front.
  kRiserTooTall,
  // Ascending, a step seen by its tread alone whose tread is tilted: a ramp cut into bands.
  kTiltedTread,
  // Ascending, no step shows a riser though the labels could show one: from below a flight
  // shows its risers, and treads alone at two heights are seats, shelves or a ramp's bands.
  kNoRiserInAscent,
  // Descending (up to 3 steps), a step is a riser alone, facing the robot: a descending flight's
  // risers face away from it, so that face is something else (a door jamb, a box's side).
  kRiserFacingDownstairsView,
  // Descending, the landing the flight starts from (its top tread) is tilted like a ramp: a
  // ramp seen from its top, or a sloping seat.
  kTiltedLanding,
  // A short flight (up to 3 steps) none of whose treads is level: a ramp's bands, or vertical
  // faces (a table's legs) the masks call tread.
  kNoLevelTread,
  // A one-step stair whose tread's free fit is not level or not defined: with no other step to
  // confirm it, a curb must show a level tread (a door jamb's foot or a mask's fringe does not).
  kSingleStepTreadNotLevel,
  // No surface with a defined free fit is level (treads) or vertical within max_riser_tilt_deg
  // (risers), in a flight of any length: a ramp cut into bands, whatever class they got.
  kNoUprightSurface,
  // Ascending, the depth in front of the first step shows no floor one rise under its tread,
  // the rays passing below it: a seat under its arm, a bed under a box (the estimator's depth
  // check, not findImplausibility).
  kFirstTreadAboveFloor,
  // Descending, the depth just past the landing's seen end, towards the robot, drops below the
  // landing's level: a seat, a bed or a table top beside the robot, not the floor it stands on
  // (the estimator's depth check).
  kLandingDropsTowardsRobot,
  // Neighbouring steps' seen extents along the nosing hardly overlap: two pieces of furniture
  // side by side (a sofa's arm beside its seat), not treads one behind the other.
  kStepsSideBySide,
  // A flight of two or more steps none of whose rises was measured (no two treads' heights, no
  // riser from a tread up to the next): it shows no height between its steps, as the depth-only
  // evidence (depthStairIsPlausible) requires; a seat's back and a shelf labelled riser only.
  kNoRiseMeasured,
  // A short flight (up to 3 steps) with a rise smaller than the depth's noise at its distance
  // (kDepthNoisePerM2 times the squared distance): beyond about 4 m a few centimetres between
  // two patches of one floor are noise, not a step.
  kRiseWithinDepthNoise,
};

// The largest tilt of a tread seen without its riser in an ascending flight (degrees): a free
// fit of a level tread to the depth is level within a degree or two, a ramp is 5-15 degrees.
constexpr double kMaxLevelTreadTiltDeg = 4.0;
// A tread's free fit farther than this off level measures no tilt of a tread: a vertical face,
// or a strip so thin (a mask's sliver along a nosing) that its fit turns about its long axis.
constexpr double kMaxMeasuredTreadTiltDeg = 60.0;
// One sigma of the depth camera's range noise per square metre of range (the D435i's, as the
// level bands' and the cloud filter's): a rise below it at its step's distance is not measured.
constexpr double kDepthNoisePerM2 = 0.003;

// What contradicts the estimate's stair (kNone: nothing, or no stair). Rises are limited by
// params.min_rise / max_rise. risers_labelled: the frame's labels can show risers (false where
// the caller withheld the riser class or its classifier found none, as in the depth's passes;
// StairObservation::risers_labelled).
Implausibility findImplausibility(const StairEstimate& estimate, const StairModelParams& params,
                                  bool risers_labelled = true);
const char* implausibilityName(Implausibility implausibility);

}  // namespace stairnet
