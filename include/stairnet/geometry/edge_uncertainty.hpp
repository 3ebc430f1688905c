#pragma once

#include <vector>

#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

// The footholds' edge uncertainties (one sigma, metres): each step's own edge sigmas (from the
// points along the edge) plus what they leave out, measured from the flight's own redundancy:
// - yaw: the climbing direction's error turns the nosing about the tread's middle, moving its
//   ends by half the nosing's length times that angle. The angle is the RMS of the risers'
//   horizontal normals about the climbing direction (they agree with each other, not with the
//   direction, when one bad surface pulled it).
// - the lattice: nosings lie a run apart; a nosing off the flight's median lattice by r is
//   known no better than r (a nosing of a merged or misplaced step, a wrong overhang).
// The back edge (the next nosing) takes the next step's lattice residual.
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
