#include "stairnet/geometry/stair_track.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/geometry/stair_tracker.hpp"

namespace stairnet {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

double square(double v) { return v * v; }

// Horizontal unit climbing direction of an estimate (fixed frame: z up).
Eigen::Vector2d climbDirection2d(const StairEstimate& estimate) {
  const Eigen::Vector3d climb = estimate.climbDirection();
  const Eigen::Vector2d horizontal(climb.x(), climb.y());
  const double norm = horizontal.norm();
  return norm > 1e-9 ? Eigen::Vector2d(horizontal / norm) : Eigen::Vector2d::UnitX();
}

// A measurement fused into `filter` with its variance floored, gated once `settled`.
void fuseValue(const StairTrackerParams& params, bool settled, ScalarKalman& filter, double value,
               double stddev) {
  if (!std::isfinite(value)) return;
  const double variance = square(std::max(finiteOr(stddev, 0.0), params.min_parameter_stddev));
  if (settled) {
    filter.gatedUpdate(value, variance, params.outlier_gate_sigmas, params.max_rejections);
  } else {
    filter.update(value, variance);
  }
}

// The stair's yaw, mean rise and run (not from the first detection: it initialised them) and
// width.
void fuseShape(const StairTrackerParams& params, const StairEstimate& detection, bool first,
               bool settled, StairTrack& track) {
  if (!first) {
    const double yaw = climbYaw(detection);
    // The filter's mean is continuous: measure the yaw relative to it.
    const double unwrapped = track.yaw.mean + wrapAngle(yaw - track.yaw.mean);
    track.yaw.update(unwrapped, square(params.yaw_stddev_deg * kDegree));
    fuseValue(params, settled, track.rise, detection.mean_rise, detection.mean_rise_stddev);
    fuseValue(params, settled, track.run, detection.mean_run, detection.mean_run_stddev);
  }
  fuseValue(params, settled, track.width, detection.width, detection.width_stddev);
}

// Lattice step 0's nosing centre, from every detected step moved back along the lattice; along
// the climbing direction and in height each step is a sharp measurement, sideways only a step
// whose both ends were seen (its width is known).
void fuseOrigin(const StairTrackerParams& params, const StairEstimate& detection,
                const LatticeFit& fit, bool first, bool settled, StairTrack& track) {
  const double gate = params.outlier_gate_sigmas;
  const Eigen::Vector2d climb(std::cos(track.yaw.mean), std::sin(track.yaw.mean));
  const Eigen::Vector2d lateral(-climb.y(), climb.x());
  double along_sum = 0.0, weight_sum = 0.0, z_sum = 0.0, lateral_sum = 0.0;
  int lateral_count = 0;
  for (std::size_t i = 0; i < detection.steps.size(); ++i) {
    const StairStepEstimate& step = detection.steps[i];
    const int k = fit.lattice[i];
    const Eigen::Vector3d centre = step.nosingCentre();
    // Each lattice step away adds the run's and rise's uncertainty.
    const double variance =
        square(params.min_position_stddev) + square(k) * (track.run.variance + track.rise.variance);
    along_sum += (centre.head<2>().dot(climb) - k * track.run.mean) / variance;
    z_sum += (centre.z() - k * track.rise.mean) / variance;
    weight_sum += 1.0 / variance;
    if (std::isfinite(step.width)) {
      lateral_sum += centre.head<2>().dot(lateral);
      ++lateral_count;
    }
  }
  if (first || !(weight_sum > 0.0)) return;
  const double along = along_sum / weight_sum;
  const double z = z_sum / weight_sum;
  // The steps of one frame share its systematic errors: no better than one step.
  const double variance = std::max(1.0 / weight_sum, square(params.min_position_stddev));
  const double predicted_along = track.xy.mean.dot(climb);
  const bool outlier = settled && (std::abs(along - predicted_along) >
                                       gate * std::sqrt(track.xy.varianceAlong(climb) + variance) ||
                                   track.z.normalisedInnovation(z, variance) > gate);
  if (outlier && track.position_rejections < params.max_rejections) {
    ++track.position_rejections;
    return;
  }
  track.position_rejections = 0;
  track.xy.updateAlong(climb, along, variance);
  track.z.update(z, variance);
  if (lateral_count > 0) {
    track.xy.updateAlong(lateral, lateral_sum / lateral_count, square(params.min_position_stddev));
  }
}

// Each detected step's rise, run and width into its lattice step's filters.
void fuseSteps(const StairTrackerParams& params, const StairEstimate& detection,
               const LatticeFit& fit, StairTrack& track) {
  for (std::size_t i = 0; i < detection.steps.size(); ++i) {
    const StairStepEstimate& step = detection.steps[i];
    StepTrack& step_track = track.steps[fit.lattice[i]];
    ++step_track.hits;
    step_track.riser_hits += step.has_riser ? 1 : 0;
    const bool step_settled = step_track.hits > params.min_hits;
    // A step's rise or run this far off the stair's is a bad measurement, not that step's own
    // shape (close to a stair the masks halve the lowest visible rise): the same rule as for
    // starting a track on a known stair.
    const auto plausible = [](double value, const ScalarKalman& stair, double fraction) {
      return !stair.initialised || std::abs(value - stair.mean) <= fraction * stair.mean;
    };
    if (plausible(step.rise, track.rise, params.max_lattice_rise_fraction)) {
      fuseValue(params, step_settled, step_track.rise, step.rise, step.rise_stddev);
    }
    if (plausible(step.run, track.run, params.max_lattice_run_fraction)) {
      fuseValue(params, step_settled, step_track.run, step.run, step.run_stddev);
    }
    fuseValue(params, step_settled, step_track.width, step.width, step.width_stddev);
  }
}

// The lattice steps to report, in lattice order: those seen in min_hits detections, less a
// floor "step" at the bottom.
std::vector<int> reportedSteps(const StairTrackerParams& params, const StairTrack& track) {
  // Only steps seen in min_hits detections: one odd detection (the floor labelled tread, a
  // stray surface that linked) must not add a step for the track's whole life.
  std::vector<int> order;
  for (const auto& entry : track.steps) {
    if (entry.second.hits >= params.min_hits) order.push_back(entry.first);
  }
  // The bottom of the flight: a "step" there that never showed a riser below it nor a rise is
  // the floor the riser of the step above stands on (the floor labelled tread, in a few frames
  // in a row close to a stair); reported, it would become the first step, at floor height.
  while (order.size() > 1) {
    const StepTrack& lowest = track.steps.at(order.front());
    const StepTrack& above = track.steps.at(order[1]);
    if (lowest.riser_hits > 0 || lowest.rise.initialised || !above.rise.initialised) break;
    order.erase(order.begin());
  }
  return order;
}

// The stair-wide values: id, direction, confidence, mean shape.
void reportSummary(const StairTrackerParams& params, const StairTrack& track, StairEstimate& out) {
  out.detected = true;
  out.gravity_aligned = true;
  // A track that started on a stair is that stair: it reports its id before taking it over.
  out.stair_id = track.supersedes != 0 ? track.supersedes : track.id;
  out.direction = track.descending_votes > track.ascending_votes ? StairDirection::kDescending
                                                                 : StairDirection::kAscending;
  out.confidence = std::clamp(
      track.confidence * std::min(1.0, static_cast<double>(track.hits) / (params.min_hits + 3)),
      0.0, 1.0);
  out.mean_rise = track.rise.mean;
  out.mean_run = track.run.mean;
  out.width = track.width.initialised ? track.width.mean : kNotEstimated;
  out.mean_rise_stddev = track.rise.stddev();
  out.mean_run_stddev = track.run.stddev();
  out.width_stddev = track.width.initialised ? track.width.stddev() : kNotEstimated;
}

// Lattice step k as the report's step, relative to the first reported nosing.
void reportStep(const StairTrack& track, const StepTrack& step_track, int k,
                const Eigen::Vector3d& centre, const Eigen::Vector3d& first_nosing,
                const Eigen::Vector3d& climb, const Eigen::Vector3d& lateral, double stair_width,
                StairStepEstimate& step) {
  const auto value = [](const ScalarKalman& f) { return f.initialised ? f.mean : kNotEstimated; };
  const auto sd = [](const ScalarKalman& f) { return f.initialised ? f.stddev() : kNotEstimated; };
  step.rise = value(step_track.rise);
  step.run = value(step_track.run);
  step.width = value(step_track.width);
  step.rise_stddev = sd(step_track.rise);
  step.run_stddev = sd(step_track.run);
  step.width_stddev = sd(step_track.width);
  const double half = 0.5 * finiteOr(step.width, finiteOr(stair_width, 1.0));
  step.nosing_start = centre - half * lateral;
  step.nosing_end = centre + half * lateral;
  step.has_tread = true;
  step.tread_plane.normal = Eigen::Vector3d::UnitZ();
  step.tread_plane.offset = -centre.z();
  step.height = centre.z() - first_nosing.z();
  step.nosing_x = climb.dot(centre - first_nosing);
  step.visible_depth = finiteOr(step.run, track.run.mean);
  // The outline from the filtered lattice: a nosing's uncertainty grows with its distance from
  // the lattice origin; the back edge (nosing + run) adds the run's; sides only where the
  // width was measured.
  step.nosing_stddev =
      std::sqrt(track.xy.varianceAlong(climb.head<2>()) + square(k) * track.run.variance);
  step.back_at_border = !std::isfinite(step.run);
  step.back_stddev =
      step.back_at_border ? kNotEstimated : std::hypot(step.nosing_stddev, step.run_stddev);
  step.start_side_at_border = step.end_side_at_border = !std::isfinite(step.width);
  step.start_side_stddev = step.end_side_stddev = step.width_stddev / std::sqrt(2.0);
}

}  // namespace

double wrapAngle(double angle) { return std::remainder(angle, 2.0 * kPi); }

double climbYaw(const StairEstimate& estimate) {
  const Eigen::Vector2d climb = climbDirection2d(estimate);
  return std::atan2(climb.y(), climb.x());
}

void predictTrack(const StairTrackerParams& params, double time, StairTrack& track) {
  const double dt = std::max(0.0, time - track.last_predict);
  track.last_predict = std::max(track.last_predict, time);
  const double position = square(params.position_drift);
  const double parameter = square(params.parameter_drift);
  track.xy.predict(position, dt);
  track.z.predict(position, dt);
  track.yaw.predict(square(params.yaw_drift_deg * kDegree), dt);
  track.rise.predict(parameter, dt);
  track.run.predict(parameter, dt);
  track.width.predict(parameter, dt);
  for (auto& entry : track.steps) {
    entry.second.rise.predict(parameter, dt);
    entry.second.run.predict(parameter, dt);
    entry.second.width.predict(parameter, dt);
  }
}

void fuseDetection(const StairTrackerParams& params, const StairEstimate& detection,
                   const LatticeFit& fit, double time, StairTrack& track) {
  const bool settled = track.hits >= params.min_hits || track.shape_settled;
  const bool first = track.hits == 0;
  ++track.hits;
  track.last_update = time;
  track.confidence += (detection.confidence - track.confidence) / std::min(track.hits, 10);
  if (detection.direction == StairDirection::kAscending) ++track.ascending_votes;
  if (detection.direction == StairDirection::kDescending) ++track.descending_votes;
  fuseShape(params, detection, first, settled, track);
  fuseOrigin(params, detection, fit, first, settled, track);
  fuseSteps(params, detection, fit, track);
}

bool reportTrack(const StairTrackerParams& params, const StairTrack& track,
                 const Eigen::Vector3d& robot_position, StairEstimate& out) {
  std::vector<int> order = reportedSteps(params, track);
  if (order.empty()) return false;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d climb(std::cos(track.yaw.mean), std::sin(track.yaw.mean), 0.0);
  const Eigen::Vector3d lateral = up.cross(climb);
  const Eigen::Vector3d origin(track.xy.mean.x(), track.xy.mean.y(), track.z.mean);
  const auto nosing = [&](int k) {
    return Eigen::Vector3d(origin + k * track.run.mean * climb + k * track.rise.mean * up);
  };
  reportSummary(params, track, out);
  // Steps in walking order: up the lattice when ascending, down it when descending.
  if (out.direction == StairDirection::kDescending) std::reverse(order.begin(), order.end());
  const Eigen::Vector3d first_nosing = nosing(order.front());
  out.stair_pose = Eigen::Isometry3d::Identity();
  out.stair_pose.linear().col(0) = climb;
  out.stair_pose.linear().col(1) = lateral;
  out.stair_pose.linear().col(2) = up;
  out.stair_pose.translation() = first_nosing;
  out.step_count = static_cast<int>(order.size());
  out.distance_to_first_step = std::abs(climb.dot(first_nosing - robot_position));
  out.steps.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int k = order[i];
    StairStepEstimate& step = out.steps[i];
    step = StairStepEstimate();
    step.index = static_cast<int>(i);
    reportStep(track, track.steps.at(k), k, nosing(k), first_nosing, climb, lateral, out.width,
               step);
  }
  return true;
}

}  // namespace stairnet
