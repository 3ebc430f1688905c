#include "robot_floor_check.hpp"

#include <algorithm>
#include <cmath>

#include "level_probe.hpp"

namespace stairnet {
namespace stair_passes {
namespace {

// Samples this far (metres) beyond the tested edge, at least: far enough that a ray passing the
// probed line where no floor is goes on well past it before it meets the piece's front or the floor
// below: at 6 cm (the step pairing's) it meets the front within the height slack.
constexpr double kProbe = 0.2;
// A height error of the probed line (metres) before a sample counts as farther: the rises of a
// flight differ by a centimetre or two, the measured tread heights by as much.
constexpr double kHeightSlack = 0.05;
// The line's floor is missing where this share of the samples with depth lies farther, and at
// least a third of the samples have depth.
constexpr double kFartherShare = 0.7;

// Where most of the line lies outside the image (a landing's end near the image's bottom), the
// samples in view decide, if they are at least this many.
constexpr int kMinValidSamples = 4;

bool dropsBelow(const LevelProbe& probe) {
  const int in_view = probe.samples - probe.outside;
  return probe.valid >= std::max(kMinValidSamples, in_view / 3) &&
         probe.farther >= kFartherShare * probe.valid;
}

bool usable(const StairObservation& observation, const StairEstimate& estimate) {
  return observation.depth != nullptr && !observation.depth->empty() && estimate.detected &&
         !estimate.steps.empty();
}

// The stair frame's axes with x pointing `towards` (horizontal), z up.
Axes axesTowards(const StairEstimate& estimate, const Eigen::Vector3d& towards) {
  return axesFrom(towards, estimate.up());
}

// Lateral extent of a step in `axes` (y), low end first.
void lateralExtent(const Axes& axes, const StairStepEstimate& step, double& low, double& high) {
  const double a = axes.y.dot(step.nosing_start), b = axes.y.dot(step.nosing_end);
  low = std::min(a, b);
  high = std::max(a, b);
}

}  // namespace

bool firstTreadAboveFloor(const StairObservation& observation, const StairEstimate& estimate) {
  if (!usable(observation, estimate) || estimate.direction != StairDirection::kAscending) {
    return false;
  }
  const StairStepEstimate& first = estimate.steps.front();
  if (!first.has_tread || !std::isfinite(estimate.mean_rise)) return false;
  if (!std::isfinite(first.nosing_start.sum() + first.nosing_end.sum())) return false;
  // x upstairs: the probe goes from the nosing towards the robot.
  const Axes axes = axesTowards(estimate, estimate.climbDirection());
  double low = 0.0, high = 0.0;
  lateralExtent(axes, first, low, high);
  const Eigen::Vector3d nosing = first.nosingCentre();
  const LevelProbe probe = probeLevelLine(observation, axes, axes.x.dot(nosing), kProbe, low, high,
                                          axes.z.dot(nosing) - estimate.mean_rise, kHeightSlack);
  return dropsBelow(probe);
}

bool landingDropsTowardsRobot(const StairObservation& observation, const StairEstimate& estimate) {
  if (!usable(observation, estimate) || estimate.direction != StairDirection::kDescending) {
    return false;
  }
  const StairStepEstimate& landing = estimate.steps.front();
  if (!landing.has_tread || landing.back_at_border || !std::isfinite(landing.visible_depth)) {
    return false;
  }
  if (!std::isfinite(landing.nosing_start.sum() + landing.nosing_end.sum())) return false;
  // The stair frame's x points upstairs, towards the robot above a descent; the probe's axes
  // point the other way, so that it goes from the landing's end towards the robot.
  const Axes axes = axesTowards(estimate, -estimate.climbDirection());
  double low = 0.0, high = 0.0;
  lateralExtent(axes, landing, low, high);
  const Eigen::Vector3d end =
      landing.nosingCentre() + landing.visible_depth * estimate.climbDirection();
  const LevelProbe probe = probeLevelLine(observation, axes, axes.x.dot(end), kProbe, low, high,
                                          axes.z.dot(end), kHeightSlack);
  return dropsBelow(probe);
}

}  // namespace stair_passes
}  // namespace stairnet
