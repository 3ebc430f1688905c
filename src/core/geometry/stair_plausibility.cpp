#include "stairnet/geometry/stair_plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "stairnet/geometry/stair_model.hpp"

namespace stairnet {
namespace {

// Slack on the rise limits for measurement noise (metres), as the flight chain's.
constexpr double kRiseSlack = 0.005;
// Flights of up to this many steps must not show a riser taller than a rise, nor, descending,
// a riser alone.
constexpr std::size_t kMaxShortFlightSteps = 3;
// Neighbouring steps' seen extents along the nosing overlap by at least this share of the
// narrower one.
constexpr double kMinLateralOverlapShare = 0.5;

bool riseWithin(double rise, const StairModelParams& params) {
  return std::isfinite(rise) && rise >= params.min_rise - kRiseSlack &&
         rise <= params.max_rise + kRiseSlack;
}

// A tread whose free fit is defined and level.
bool levelTread(const StairStepEstimate& step) {
  return step.has_tread && std::isfinite(step.tread_tilt_deg) &&
         step.tread_tilt_deg <= kMaxLevelTreadTiltDeg;
}

// Seen from above, the landing is the nearest tread and the most steeply seen, and the free fit
// of a landing is level within 3.5 degrees on real flights; a ramp is 5-15 degrees. (A fit
// beyond kMaxMeasuredTreadTiltDeg is a sliver of the landing's edge: the other steps decide.)
bool tiltedLanding(const StairEstimate& estimate) {
  const StairStepEstimate& landing = estimate.steps.front();
  return estimate.direction == StairDirection::kDescending && landing.has_tread &&
         std::isfinite(landing.tread_tilt_deg) && landing.tread_tilt_deg > kMaxLevelTreadTiltDeg &&
         landing.tread_tilt_deg < kMaxMeasuredTreadTiltDeg;
}

// Treads are level: in a short flight at least one of those whose free fit is defined is.
bool noLevelTread(const StairEstimate& estimate) {
  const auto measured = [](const StairStepEstimate& step) {
    return step.has_tread && std::isfinite(step.tread_tilt_deg);
  };
  return estimate.steps.size() <= kMaxShortFlightSteps &&
         std::any_of(estimate.steps.begin(), estimate.steps.end(), measured) &&
         std::none_of(estimate.steps.begin(), estimate.steps.end(), levelTread);
}

// Most surfaces with points have a defined free fit, and none of those is level (a tread) or
// vertical (a riser): a ramp's bands whatever class the masks gave them, in a flight of any
// length. A real flight whose treads the masks call riser fits only a few of its mixed
// surfaces, and those tilt as much: most of its surfaces fit no plane, and it is kept.
bool noUprightSurface(const StairEstimate& estimate, const StairModelParams& params) {
  int seen = 0, fitted = 0;
  for (const StairStepEstimate& step : estimate.steps) {
    if (step.has_tread && step.tread_point_count > 0) {
      ++seen;
      if (std::isfinite(step.tread_tilt_deg)) {
        if (step.tread_tilt_deg <= kMaxLevelTreadTiltDeg) return false;
        ++fitted;
      }
    }
    if (step.has_riser && step.riser_point_count > 0) {
      ++seen;
      if (std::isfinite(step.riser_tilt_deg)) {
        if (step.riser_tilt_deg <= params.max_riser_tilt_deg) return false;
        ++fitted;
      }
    }
  }
  return fitted > 0 && 2 * fitted > seen;
}

// The step's seen extent along the nosing, in the stair frame (y), low end first.
std::pair<double, double> lateralExtent(const StairEstimate& estimate,
                                        const StairStepEstimate& step) {
  const Eigen::Vector3d lateral = estimate.stair_pose.linear().col(1);
  const Eigen::Vector3d origin = estimate.stair_pose.translation();
  const double a = lateral.dot(step.nosing_start - origin);
  const double b = lateral.dot(step.nosing_end - origin);
  return {std::min(a, b), std::max(a, b)};
}

bool sideAtBorder(const StairStepEstimate& step) {
  return step.start_side_at_border || step.end_side_at_border;
}

// A flight's steps span the same width: each tread lies behind the one below it, so the seen
// extents of neighbouring steps overlap along the nosing. Two pieces of furniture a rise apart
// stand side by side (a sofa's arm beside its seat, a box beside a bed): their extents barely
// overlap.
bool stepsSideBySide(const StairEstimate& estimate) {
  for (std::size_t i = 0; i + 1 < estimate.steps.size(); ++i) {
    const auto [low_a, high_a] = lateralExtent(estimate, estimate.steps[i]);
    const auto [low_b, high_b] = lateralExtent(estimate, estimate.steps[i + 1]);
    if (!std::isfinite(low_a + high_a + low_b + high_b)) continue;
    // A side at the image border is where the view ends: the step may go on past it, and a
    // stair frame turned by a poor fit shifts such extents (a descent with both sides cut).
    if (sideAtBorder(estimate.steps[i]) || sideAtBorder(estimate.steps[i + 1])) continue;
    const double narrower = std::min(high_a - low_a, high_b - low_b);
    const double overlap = std::min(high_a, high_b) - std::max(low_a, low_b);
    if (overlap < kMinLateralOverlapShare * narrower) return true;
  }
  return false;
}

// Two or more steps, and not one rise measured among them.
bool noRiseMeasured(const StairEstimate& estimate) {
  return estimate.steps.size() >= 2 &&
         std::none_of(estimate.steps.begin(), estimate.steps.end(),
                      [](const StairStepEstimate& step) { return std::isfinite(step.rise); });
}

// A short flight with a rise below the depth's noise at its nosing's horizontal distance from
// the robot (a lower bound of the camera's range to it, so the noise is not overrated).
bool riseWithinDepthNoise(const StairEstimate& estimate) {
  if (estimate.steps.size() > kMaxShortFlightSteps ||
      !std::isfinite(estimate.distance_to_first_step)) {
    return false;
  }
  return std::any_of(
      estimate.steps.begin(), estimate.steps.end(), [&](const StairStepEstimate& step) {
        const double distance = estimate.distance_to_first_step + std::abs(step.nosing_x);
        return std::isfinite(step.rise) && step.rise < kDepthNoisePerM2 * distance * distance;
      });
}

}  // namespace

Implausibility findImplausibility(const StairEstimate& estimate, const StairModelParams& params,
                                  bool risers_labelled) {
  if (!estimate.detected || estimate.steps.empty()) return Implausibility::kNone;
  if (estimate.steps.size() == 1) {
    const StairStepEstimate& step = estimate.steps.front();
    if (!step.has_riser || !step.has_tread || !riseWithin(step.rise, params)) {
      return Implausibility::kIncompleteSingleStep;
    }
    if (!levelTread(step)) return Implausibility::kSingleStepTreadNotLevel;
  }
  const bool ascending = estimate.direction == StairDirection::kAscending;
  const bool descending = estimate.direction == StairDirection::kDescending;
  if (ascending && risers_labelled && estimate.steps.size() >= 2 &&
      std::none_of(estimate.steps.begin(), estimate.steps.end(),
                   [](const StairStepEstimate& step) { return step.has_riser; })) {
    return Implausibility::kNoRiserInAscent;
  }
  // In a longer flight a far riser's edges blur into the treads beside it, and the other steps
  // carry the evidence.
  const bool short_flight = estimate.steps.size() <= kMaxShortFlightSteps;
  for (const StairStepEstimate& step : estimate.steps) {
    if (short_flight && std::isfinite(step.riser_height) &&
        step.riser_height > params.max_rise + kRiseSlack) {
      return Implausibility::kRiserTooTall;
    }
    // Seen from below, a flight shows its risers; a step without one has only its tread to
    // tell it from a ramp. (From above, a tread's free fit takes in the nosing's mixed depth
    // and often tilts by tens of degrees, so the test is for ascending flights only.)
    if (ascending && step.has_tread && !step.has_riser && std::isfinite(step.tread_tilt_deg) &&
        step.tread_tilt_deg > kMaxLevelTreadTiltDeg) {
      return Implausibility::kTiltedTread;
    }
    // (A tread's edge band the masks call riser may pair with it: only a step that is a riser
    // alone, and in a longer flight the other steps carry the evidence.)
    if (short_flight && descending && step.has_riser && !step.has_tread) {
      return Implausibility::kRiserFacingDownstairsView;
    }
  }
  if (tiltedLanding(estimate)) return Implausibility::kTiltedLanding;
  if (noLevelTread(estimate)) return Implausibility::kNoLevelTread;
  if (noUprightSurface(estimate, params)) return Implausibility::kNoUprightSurface;
  if (stepsSideBySide(estimate)) return Implausibility::kStepsSideBySide;
  if (noRiseMeasured(estimate)) return Implausibility::kNoRiseMeasured;
  if (riseWithinDepthNoise(estimate)) return Implausibility::kRiseWithinDepthNoise;
  return Implausibility::kNone;
}

const char* implausibilityName(Implausibility implausibility) {
  switch (implausibility) {
    case Implausibility::kIncompleteSingleStep:
      return "single step without riser, tread and rise";
    case Implausibility::kRiserTooTall:
      return "riser taller than a rise";
    case Implausibility::kTiltedTread:
      return "tread alone not level";
    case Implausibility::kNoRiserInAscent:
      return "ascending without a riser";
    case Implausibility::kRiserFacingDownstairsView:
      return "riser facing a descending view";
    case Implausibility::kTiltedLanding:
      return "landing of a descent not level";
    case Implausibility::kNoLevelTread:
      return "no level tread";
    case Implausibility::kSingleStepTreadNotLevel:
      return "single step without a level tread";
    case Implausibility::kNoUprightSurface:
      return "no level tread or vertical riser";
    case Implausibility::kFirstTreadAboveFloor:
      return "first tread more than a rise above the floor";
    case Implausibility::kLandingDropsTowardsRobot:
      return "landing drops towards the robot";
    case Implausibility::kStepsSideBySide:
      return "steps side by side";
    case Implausibility::kNoRiseMeasured:
      return "no rise measured";
    case Implausibility::kRiseWithinDepthNoise:
      return "rise within the depth noise";
    case Implausibility::kNone:
      break;
  }
  return "plausible";
}

}  // namespace stairnet
