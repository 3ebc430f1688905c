#pragma once

#include <cstddef>

#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

// Where a step's tread ends, along the climbing direction from its nosing (metres), with the
// one-sigma uncertainty of that end before the flight's yaw and lattice terms
// (edgeUncertainties adds those). The foot's limit is the next riser's face, which stands
// behind the next nosing by the nosing's overhang: where the next step's riser plane was
// measured, the end is that plane at the tread's two ends (the nearer one), and its sigma the
// plane's own (the nosing's error does not enter: the end is placed where the plane is).
// Otherwise the run (the next nosing; its sigma back_stddev), or the tread's visible end when
// the run is unknown; NaN when neither is known. A face more than 6 cm behind the next nosing
// or 1 cm in front of it is taken for a mispaired surface (the nosing spacing is used).
struct TreadBack {
  double depth = kNotEstimated;
  double stddev = kNotEstimated;
  bool from_riser_face = false;
};

// The step above step i up the flight (the next one in walking order ascending, the previous
// one descending), or -1 where there is none.
std::ptrdiff_t nextStepUp(const StairEstimate& estimate, std::size_t i);

TreadBack treadBack(const StairEstimate& estimate, std::size_t i);

}  // namespace stairnet
