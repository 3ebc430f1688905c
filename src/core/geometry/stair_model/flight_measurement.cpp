#include "flight_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace stairnet {
namespace stair_passes {
namespace {

// Per step of the flight (climbing order): the rise from the step below (the first step's from
// its riser alone) and the run to the step above, with their uncertainties; NaN: not measured.
struct Spacing {
  std::vector<double> rise, rise_sd, run, run_sd;
};

// Rise of a step from its riser alone (riser bottom to tread), when its bottom edge is real.
double riserRise(const StepBuild& step, const MeasuredSurfaces& surfaces, double& stddev) {
  if (step.riser < 0 || !step.height_measured || !step.riser_foot_seen) return kNotEstimated;
  const Surface& riser = surfaces.risers[static_cast<std::size_t>(step.riser)];
  if (!riser.low_edge.real()) return kNotEstimated;
  stddev = std::hypot(riser.low_edge.stddev, step.height_stddev);
  return step.height - riser.low_edge.value;
}

Spacing spacingOf(const StairModelParams& params, const MeasuredSurfaces& surfaces,
                  const std::vector<StepBuild>& flight) {
  const std::size_t n = flight.size();
  Spacing s{std::vector<double>(n, kNotEstimated), std::vector<double>(n, kNotEstimated),
            std::vector<double>(n, kNotEstimated), std::vector<double>(n, kNotEstimated)};
  for (std::size_t i = 0; i < n; ++i) {
    const StepBuild& step = flight[i];
    if (i == 0) {
      double sd = 0.0;
      s.rise[i] = riserRise(step, surfaces, sd);
      s.rise_sd[i] = std::hypot(sd, params.min_stddev);
      continue;
    }
    // Heights at the surfaces' centroids: a small or distant tread's tilt is poorly known,
    // its mean height well (and gravity, when given, is the better "up").
    const StepBuild& below = flight[i - 1];
    if (!step.height_measured || !below.height_measured) continue;
    s.rise[i] = step.height - below.height;
    s.rise_sd[i] = hypot3(step.height_stddev, below.height_stddev, params.min_stddev);
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const StepBuild& a = flight[i];
    const StepBuild& b = flight[i + 1];
    // Nosing to nosing, and riser to riser (the overhang cancels); inverse-variance mean.
    double sum = 0.0, weights = 0.0;
    if (a.nosing_valid && b.nosing_valid) {
      const double var = std::pow(hypot3(a.nosing_stddev, b.nosing_stddev, params.min_stddev), 2);
      sum += (b.nosing_x - a.nosing_x) / var;
      weights += 1.0 / var;
    }
    if (a.riser >= 0 && b.riser >= 0) {
      const Surface& ra = surfaces.risers[static_cast<std::size_t>(a.riser)];
      const Surface& rb = surfaces.risers[static_cast<std::size_t>(b.riser)];
      const double var =
          std::pow(hypot3(ra.position_stddev, rb.position_stddev, params.min_stddev), 2);
      sum += (rb.position - ra.position) / var;
      weights += 1.0 / var;
    }
    if (weights > 0.0) {
      s.run[i] = sum / weights;
      s.run_sd[i] = std::max(params.min_stddev, 1.0 / std::sqrt(weights));
    }
  }
  return s;
}

// The step's outline and spacing, relative to the first step in walking order.
void fillStepGeometry(const StairModelParams& params, const Axes& axes, const StepBuild& step,
                      const StepBuild& first, double rise, double rise_sd, double run,
                      double run_sd, StairStepEstimate& out) {
  const double min_sd = params.min_stddev;
  out.rise = rise;
  out.rise_stddev = std::isfinite(rise) ? rise_sd : kNotEstimated;
  out.run = run;
  out.run_stddev = run_sd;
  out.width = step.width;
  out.width_stddev =
      std::isfinite(step.width) ? std::hypot(step.width_stddev, min_sd) : kNotEstimated;
  out.nosing_start = axes.fromFrame(step.nosing_x, step.y_low, step.height);
  out.nosing_end = axes.fromFrame(step.nosing_x, step.y_high, step.height);
  out.height = step.height - first.height;
  out.nosing_x = step.nosing_x - first.nosing_x;
  out.nosing_from_line = step.nosing_from_line;
  out.overhang_spread = step.overhang_spread;
  out.nosing_stddev = std::hypot(step.nosing_stddev, min_sd);
  out.start_side_stddev = std::hypot(finiteOr(step.y_low_stddev, 0.0), min_sd);
  out.end_side_stddev = std::hypot(finiteOr(step.y_high_stddev, 0.0), min_sd);
  out.start_side_at_border = step.y_low_at_border;
  out.end_side_at_border = step.y_high_at_border;
  // The back edge: the nosing plus the run where the run is known (both errors add), else
  // the tread's visible end (fillStepSurfaces).
  out.back_at_border = true;
  if (std::isfinite(run)) {
    out.back_stddev = hypot3(step.nosing_stddev, run_sd, min_sd);
    out.back_at_border = false;
  }
}

// The free fit's tilt from the surface's orientation, degrees; NaN where the depth noise is
// larger than the surface's extent (its free normal means nothing).
double freeTiltDeg(const PlaneFitResult& fit) {
  return fit.free_flatness >= kMinFreeFitFlatness ? fit.free_tilt_rad / kDegree : kNotEstimated;
}

// The step's tread and riser planes and point counts; their inlier ratios add to inlier_sum
// (one per surface in `surfaces_seen`).
void fillStepSurfaces(const StairModelParams& params, const MeasuredSurfaces& surfaces,
                      const StepBuild& step, bool run_known, StairStepEstimate& out,
                      StairEstimate& estimate, double& inlier_sum, int& surfaces_seen) {
  if (step.tread >= 0) {
    const Surface& tread = surfaces.treads[static_cast<std::size_t>(step.tread)];
    out.has_tread = true;
    out.tread_plane = tread.fit.plane;
    out.tread_point_count = tread.point_count;
    out.tread_tilt_deg = freeTiltDeg(tread.fit);
    if (tread.high_edge.valid) out.visible_depth = tread.high_edge.value - step.nosing_x;
    if (!run_known && tread.high_edge.valid) {
      out.back_stddev = std::hypot(finiteOr(tread.high_edge.stddev, 0.0), params.min_stddev);
      out.back_at_border = tread.high_edge.at_border;
    }
    estimate.tread_point_count += tread.point_count;
    inlier_sum += static_cast<double>(tread.fit.inlier_count) / std::max(1, tread.point_count);
    ++surfaces_seen;
  }
  if (step.riser >= 0) {
    const Surface& riser = surfaces.risers[static_cast<std::size_t>(step.riser)];
    out.has_riser = true;
    out.riser_plane = riser.fit.plane;
    out.riser_stddev = std::hypot(riser.position_stddev, params.min_stddev);
    out.riser_point_count = riser.point_count;
    out.riser_tilt_deg = freeTiltDeg(riser.fit);
    if (riser.low_edge.real() && riser.high_edge.real()) {
      out.riser_height = riser.high_edge.value - riser.low_edge.value;
    }
    estimate.riser_point_count += riser.point_count;
    inlier_sum += static_cast<double>(riser.fit.inlier_count) / std::max(1, riser.point_count);
    ++surfaces_seen;
  }
}

// Mean (or median) over the steps' finite values, and its uncertainty: the larger of the
// propagated one and the spread's standard error.
template <typename ValueOf, typename StddevOf>
void summariseSteps(const std::vector<StairStepEstimate>& steps, ValueOf value_of,
                    StddevOf stddev_of, bool use_median, double& value, double& stddev) {
  std::vector<double> values;
  double variance_sum = 0.0;
  for (const StairStepEstimate& s : steps) {
    const double v = value_of(s);
    if (!std::isfinite(v)) continue;
    values.push_back(v);
    const double sd = stddev_of(s);
    variance_sum += std::isfinite(sd) ? sd * sd : 0.0;
  }
  if (values.empty()) return;
  const double count = static_cast<double>(values.size());
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / count;
  double spread = 0.0;
  for (double v : values) spread += (v - mean) * (v - mean);
  spread = values.size() > 1 ? std::sqrt(spread / (count - 1)) : 0.0;
  value = use_median ? upperMedian(values) : mean;
  stddev = std::max(std::sqrt(variance_sum) / count, spread / std::sqrt(count));
}

void summariseFlight(StairEstimate& estimate) {
  summariseSteps(
      estimate.steps, [](const StairStepEstimate& s) { return s.rise; },
      [](const StairStepEstimate& s) { return s.rise_stddev; }, false, estimate.mean_rise,
      estimate.mean_rise_stddev);
  summariseSteps(
      estimate.steps, [](const StairStepEstimate& s) { return s.run; },
      [](const StairStepEstimate& s) { return s.run_stddev; }, false, estimate.mean_run,
      estimate.mean_run_stddev);
  summariseSteps(
      estimate.steps, [](const StairStepEstimate& s) { return s.width; },
      [](const StairStepEstimate& s) { return s.width_stddev; }, true, estimate.width,
      estimate.width_stddev);
}

// More consistent steps, cleaner planes, steadier rises -> closer to 1.
double confidenceOf(const StairEstimate& estimate, double fit_term) {
  const double count_term = 1.0 - std::pow(0.5, static_cast<double>(estimate.steps.size()));
  double rise_spread = 0.0;
  int rises = 0;
  for (const StairStepEstimate& s : estimate.steps) {
    if (!std::isfinite(s.rise) || !std::isfinite(estimate.mean_rise)) continue;
    rise_spread += (s.rise - estimate.mean_rise) * (s.rise - estimate.mean_rise);
    ++rises;
  }
  rise_spread = rises > 1 ? std::sqrt(rise_spread / (rises - 1)) : 0.0;
  const double consistency = std::exp(-0.5 * std::pow(rise_spread / 0.02, 2));
  const double direction_term = estimate.direction == StairDirection::kUnknown ? 0.5 : 1.0;
  return std::clamp(count_term * fit_term * consistency * direction_term, 0.0, 1.0);
}

}  // namespace

void measureFlight(const StairModelParams& params, const Axes& axes, int sign, double camera_x,
                   const MeasuredSurfaces& surfaces, const std::vector<StepBuild>& flight,
                   bool gravity_aligned, StairEstimate& estimate) {
  const std::size_t n = flight.size();
  const Spacing spacing = spacingOf(params, surfaces, flight);
  // Walking order: ascending when the flight starts ahead of the camera.
  StairDirection direction = StairDirection::kUnknown;
  if (sign != 0) {
    direction = camera_x < flight.front().nosing_x ? StairDirection::kAscending
                                                   : StairDirection::kDescending;
  }
  const bool reversed = direction == StairDirection::kDescending;
  const auto walking = [&](std::size_t i) { return reversed ? n - 1 - i : i; };

  const StepBuild& first = flight[walking(0)];
  const double origin_y = 0.5 * (first.y_low + first.y_high);
  const Eigen::Vector3d origin = axes.fromFrame(first.nosing_x, origin_y, first.height);
  estimate.stair_pose.linear().col(0) = axes.x;
  estimate.stair_pose.linear().col(1) = axes.y;
  estimate.stair_pose.linear().col(2) = axes.z;
  estimate.stair_pose.translation() = origin;

  estimate.steps.resize(n);
  double inlier_sum = 0.0;
  int surfaces_seen = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t c = walking(i);
    StairStepEstimate& out = estimate.steps[i];
    out = StairStepEstimate();
    out.index = static_cast<int>(i);
    fillStepGeometry(params, axes, flight[c], first, spacing.rise[c], spacing.rise_sd[c],
                     spacing.run[c], spacing.run_sd[c], out);
    fillStepSurfaces(params, surfaces, flight[c], std::isfinite(spacing.run[c]), out, estimate,
                     inlier_sum, surfaces_seen);
  }
  summariseFlight(estimate);

  // A single step is a stair only when its own riser shows a plausible rise, and it is not
  // narrower than a stair can be (where its ends are in view): a box or a kerb-like clutter
  // surface has a step's height too.
  const double rise0 = spacing.rise[0];
  const bool plausible_single =
      n == 1 && std::isfinite(rise0) && rise0 >= params.min_rise - kLimitSlack &&
      rise0 <= params.max_rise + kLimitSlack &&
      !(std::isfinite(flight[0].width) && flight[0].width < params.min_single_step_width);
  if (n < 2 && !plausible_single) {
    estimate.clear();
    estimate.gravity_aligned = gravity_aligned;
    return;
  }
  estimate.detected = true;
  estimate.direction = direction;
  estimate.step_count = static_cast<int>(n);
  estimate.distance_to_first_step = std::abs(axes.x.dot(origin));
  estimate.confidence =
      confidenceOf(estimate, surfaces_seen > 0 ? inlier_sum / surfaces_seen : 0.0);
}

}  // namespace stair_passes
}  // namespace stairnet
