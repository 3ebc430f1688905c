#include "stairnet/geometry/edge_uncertainty.hpp"
#include "stairnet/geometry/robust_statistics.hpp"
#include "stairnet/geometry/tread_back.hpp"

#include <algorithm>
#include <cmath>

namespace stairnet {

namespace {

// RMS angle (radians) of the risers' horizontal normals about the climbing direction.
double yawUncertainty(const StairEstimate& estimate) {
  const Eigen::Vector3d x = estimate.climbDirection(), z = estimate.up();
  const Eigen::Vector3d y = z.cross(x);
  double sum = 0.0;
  int count = 0;
  for (const StairStepEstimate& step : estimate.steps) {
    if (!step.has_riser) continue;
    // Riser normals point downstairs.
    const Eigen::Vector3d n = -step.riser_plane.normal;
    const double angle = std::atan2(n.dot(y), n.dot(x));
    if (!std::isfinite(angle)) continue;
    sum += angle * angle;
    ++count;
  }
  return count > 0 ? std::sqrt(sum / count) : 0.0;
}

// Each nosing's offset from the flight's lattice (the median run from the median start), in
// climbing order of nosing_x; 0 with fewer than three steps (no redundancy).
std::vector<double> latticeResiduals(const StairEstimate& estimate) {
  const std::size_t n = estimate.steps.size();
  std::vector<double> residuals(n, 0.0);
  if (n < 3) return residuals;
  std::vector<double> runs, starts;
  for (std::size_t i = 0; i + 1 < n; ++i)
    runs.push_back(estimate.steps[i + 1].nosing_x - estimate.steps[i].nosing_x);
  const double run = upperMedian(runs);
  for (std::size_t i = 0; i < n; ++i)
    starts.push_back(estimate.steps[i].nosing_x - static_cast<double>(i) * run);
  const double start = upperMedian(starts);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = estimate.steps[i].nosing_x - start - static_cast<double>(i) * run;
    residuals[i] = std::isfinite(r) ? r : 0.0;
  }
  return residuals;
}

}  // namespace

void edgeUncertainties(const StairEstimate& estimate, std::vector<EdgeUncertainty>& out) {
  const std::size_t n = estimate.steps.size();
  out.assign(n, EdgeUncertainty());
  const double yaw = yawUncertainty(estimate);
  const std::vector<double> residuals = latticeResiduals(estimate);
  for (std::size_t i = 0; i < n; ++i) {
    const StairStepEstimate& step = estimate.steps[i];
    EdgeUncertainty& e = out[i];
    e.yaw_rad = yaw;
    const double half_length = 0.5 * finiteOr((step.nosing_end - step.nosing_start).norm(), 0.0);
    const double turn = yaw * half_length;
    const std::ptrdiff_t next = nextStepUp(estimate, i);
    const double next_residual = next >= 0 ? residuals[static_cast<std::size_t>(next)] : 0.0;
    const auto combine = [](double a, double b, double c, double d) {
      return std::sqrt(a * a + b * b + c * c + d * d);
    };
    // Tread edges that scatter against the riser faces (overhang_spread) place every nosing of
    // the frame that far off, the ones from a riser less the overhang too: the pairs' median
    // overhang rests on those edges. A back at the next riser's measured face does not use them.
    const double spread = finiteOr(step.overhang_spread, 0.0);
    e.nosing = combine(kOwnNosingSigmaScale * finiteOr(step.nosing_stddev, 0.0), turn, residuals[i],
                       spread);
    const TreadBack tread_back = treadBack(estimate, i);
    const double next_spread =
        next >= 0 && !tread_back.from_riser_face
            ? finiteOr(estimate.steps[static_cast<std::size_t>(next)].overhang_spread, 0.0)
            : 0.0;
    e.back = combine(finiteOr(tread_back.stddev, 0.0), turn, next_residual, next_spread);
    // A turned direction moves the sides' ends across as well, by half the tread's depth.
    const double tread_depth =
        std::isfinite(step.run) && step.run > 0.0 ? step.run : finiteOr(step.visible_depth, 0.0);
    const double side_turn = yaw * 0.5 * tread_depth;
    // The calibration was measured on sides the depth showed; at the image border the sigma is
    // of where the view ends, whose error against the true side nothing measures: kept.
    const auto side_sigma = [&](double own, bool at_border) {
      const double scale = at_border ? 1.0 : kOwnSideSigmaScale;
      return std::hypot(scale * finiteOr(own, 0.0), side_turn);
    };
    e.start_side = side_sigma(step.start_side_stddev, step.start_side_at_border);
    e.end_side = side_sigma(step.end_side_stddev, step.end_side_at_border);
  }
}

}  // namespace stairnet
