#pragma once

#include <vector>

#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

// The estimator's own sigmas of a nosing and of a side (from the spread of the points along
// the edge) run about twice the errors the ground truth shows: over 200 scenes at 0.5-3 m on
// each of seeds 1, 3, 4, 5 and 7, ground-truth masks' nosing error / sigma had p95 0.6-0.9 and
// the sides' 0.4-0.6. Scaled by these, p95 is about 0.8-1.1 (sides) and 0.8-1.0 (nosings), so
// that k = 2 sigmas keep about the one-sided 98 % they are meant to rather than far more. The
// back edge's (p95 1.3-1.5) stays as it is: a descending tread's back is never checked by the
// depth, so it rests on its sigma alone. So does a side at the image border (its sigma is of
// where the view ends, which the ground truth does not measure).
constexpr double kOwnNosingSigmaScale = 0.6;
constexpr double kOwnSideSigmaScale = 0.5;

// The footholds' edge uncertainties (one sigma, metres): each step's own edge sigmas (from the
// points along the edge) plus what they leave out, measured from the flight's own redundancy:
// - yaw: the climbing direction's error turns the nosing about the tread's middle, moving its
//   ends by half the nosing's length times that angle. The angle is the RMS of the risers'
//   horizontal normals about the climbing direction (they agree with each other, not with the
//   direction, when one bad surface pulled it).
// - the lattice: nosings lie a run apart; a nosing off the flight's median lattice by r is
//   known no better than r (a nosing of a merged or misplaced step, a wrong overhang).
// - edge evidence: the frame's tread edges scatter against its riser faces by the step's
//   overhang_spread; every nosing rests on them (a tread edge, or a riser less the pairs'
//   median overhang), and so does a back edge at the next nosing.
// The back edge (treadBack: the next riser's face, or the next nosing) takes the next step's
// lattice residual, and its overhang_spread unless it ends at the measured face.
struct EdgeUncertainty {
  double nosing = kNotEstimated;
  double back = kNotEstimated;
  double start_side = kNotEstimated;
  double end_side = kNotEstimated;
  double yaw_rad = 0.0;  // the flight's yaw uncertainty, the same for every step
};

// One per step of `estimate`, in its order. Unknown input sigmas count as 0.
void edgeUncertainties(const StairEstimate& estimate, std::vector<EdgeUncertainty>& out);

}  // namespace stairnet
