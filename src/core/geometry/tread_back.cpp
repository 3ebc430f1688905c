#include "stairnet/geometry/tread_back.hpp"

#include <algorithm>
#include <cmath>

namespace stairnet {

namespace {

// A measured riser face counts as the tread's end only where it stands at most this far
// (metres) behind the next nosing (the generator's and common overhangs reach 4 cm) or this far
// in front of it (the two edges' noise); elsewhere it is taken for a mispaired surface and the
// nosing spacing is used.
constexpr double kMaxRiserSetback = 0.06;
constexpr double kMaxRiserLead = 0.01;

// A riser plane turned further than this from facing down the flight (cosine) is no riser face.
constexpr double kMinRiserFacing = 0.9;

// The riser plane's distance along `climb` from a point of the nosing; NaN where the plane does
// not face down the flight.
double distanceToPlane(const Plane& riser, const Eigen::Vector3d& from,
                       const Eigen::Vector3d& climb) {
  const double facing = riser.normal.dot(climb);  // the normal points downstairs: negative
  if (!(facing < -kMinRiserFacing)) return kNotEstimated;
  return -riser.signedDistance(from) / facing;
}

}  // namespace

std::ptrdiff_t nextStepUp(const StairEstimate& estimate, std::size_t i) {
  const std::size_t n = estimate.steps.size();
  const bool descending_order = n >= 2 && estimate.steps[1].nosing_x < estimate.steps[0].nosing_x;
  const std::ptrdiff_t next = static_cast<std::ptrdiff_t>(i) + (descending_order ? -1 : 1);
  return next >= 0 && next < static_cast<std::ptrdiff_t>(n) ? next : -1;
}

TreadBack treadBack(const StairEstimate& estimate, std::size_t i) {
  const StairStepEstimate& step = estimate.steps[i];
  TreadBack back;
  back.stddev = step.back_stddev;
  const bool run_known = std::isfinite(step.run) && step.run > 0.0;
  back.depth = run_known ? step.run : step.visible_depth;
  const std::ptrdiff_t next = nextStepUp(estimate, i);
  if (!run_known || next < 0) return back;
  const StairStepEstimate& above = estimate.steps[static_cast<std::size_t>(next)];
  if (!above.has_riser || !std::isfinite(above.riser_stddev)) return back;
  const Eigen::Vector3d climb = estimate.climbDirection();
  const double at_start = distanceToPlane(above.riser_plane, step.nosing_start, climb);
  const double at_end = distanceToPlane(above.riser_plane, step.nosing_end, climb);
  const auto plausible = [&](double face) {
    return face >= step.run - kMaxRiserLead && face <= step.run + kMaxRiserSetback;
  };
  if (!plausible(at_start) || !plausible(at_end)) return back;
  const double face = std::min(at_start, at_end);
  back.depth = face;
  back.stddev = above.riser_stddev;
  back.from_riser_face = true;
  return back;
}

}  // namespace stairnet
