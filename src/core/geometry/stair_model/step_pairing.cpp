#include "step_pairing.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "level_probe.hpp"

namespace stairnet {
namespace stair_passes {
namespace {

// A riser cut by the image border counts as a step when it shows at least its typical height
// less this (metres) or 10 % of it.
constexpr double kCutRiserTolerance = 0.01;

// The floor test of a tread seen without a riser: depth samples across its width this far
// (metres) in front of its front edge, on its plane within planeTolerance; the plane goes on
// when this share of them lies on it.
constexpr double kFrontProbe = 0.06;
constexpr double kFrontContinuesShare = 0.7;
// The foot test of a riser: the floor it stands on, this far (metres) in front of its bottom
// edge; not seen where this share of the samples with depth lies off that floor (nearer: hidden;
// farther: the riser hangs above the floor, as a table's apron).
constexpr double kFootProbe = 0.06;
constexpr double kFootOffShare = 0.7;
// Where the bottom edge is off the floor by up to this much (metres), the floor's depth still
// does not count as nearer (at a grazing view a centimetre of height is many of range).
constexpr double kFootHeightError = 0.04;

// Which riser each tread pairs with, and which risers are taken.
struct Pairing {
  std::vector<int> riser_of_tread;  // -1: none
  std::vector<bool> riser_used;
  // False where the tread's front lies farther from its riser than the match distance: a mask
  // took the edge, and it is no nosing.
  std::vector<bool> front_is_nosing;
};

// The matched pairs' nosing overhang (riser set back behind the nosing) with its uncertainty,
// and tread-board thickness (riser top below the tread); applied to risers seen alone.
struct NosingOffsets {
  double overhang = 0.0;
  double overhang_stddev = 0.02;
  double thickness = 0.0;
  // The pairs' overhangs' robust spread; NaN with fewer than two pairs.
  double spread = kNotEstimated;
};

// A surface's lateral (stair-frame y) extent: its edges, or its centre where one is unknown.
void lateralRange(const Surface& s, double& y_low, double& y_high) {
  y_low = s.right_edge.valid ? s.right_edge.value : s.lateral_centre;
  y_high = s.left_edge.valid ? s.left_edge.value : s.lateral_centre;
}

void setLateral(StepBuild& step, const Surface& s) {
  lateralRange(s, step.y_low, step.y_high);
  step.y_low_at_border = !s.right_edge.real();
  step.y_high_at_border = !s.left_edge.real();
  step.y_low_stddev = s.right_edge.stddev;
  step.y_high_stddev = s.left_edge.stddev;
  if (s.right_edge.real() && s.left_edge.real()) {
    step.width = step.y_high - step.y_low;
    step.width_stddev = std::hypot(s.right_edge.stddev, s.left_edge.stddev);
  } else {
    step.width = kNotEstimated;
    step.width_stddev = kNotEstimated;
  }
}

Pairing pairRisersWithTreads(const StairModelParams& params, const MeasuredSurfaces& surfaces) {
  const std::vector<Surface>& treads = surfaces.treads;
  const std::vector<Surface>& risers = surfaces.risers;
  const double tolerance = params.surface_match_distance;
  Pairing pairing;
  pairing.riser_of_tread.assign(treads.size(), -1);
  pairing.riser_used.assign(risers.size(), false);
  std::vector<std::tuple<double, int, int>> pairs;
  for (std::size_t r = 0; r < risers.size(); ++r) {
    const Surface& riser = risers[r];
    if (!riser.high_edge.valid) continue;
    for (std::size_t t = 0; t < treads.size(); ++t) {
      const Surface& tread = treads[t];
      const double dz = std::abs(riser.high_edge.value - tread.position);
      // How far the tread's visible front lies off the riser: up to the setback limit when
      // one mask took the other's edge (the riser's the tread's front, or the tread's the
      // riser's top, which re-projected onto the tread plane lands in front of the riser).
      const double setback = tread.low_edge.valid ? tread.low_edge.value - riser.position : 0.0;
      const bool in_front_of_back =
          !tread.high_edge.valid || riser.position < tread.high_edge.value - tolerance;
      if (dz <= tolerance && std::abs(setback) <= std::max(tolerance, params.max_tread_setback) &&
          in_front_of_back) {
        pairs.emplace_back(dz + std::abs(setback), static_cast<int>(t), static_cast<int>(r));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [score, t, r] : pairs) {
    (void)score;
    if (pairing.riser_of_tread[static_cast<std::size_t>(t)] >= 0 ||
        pairing.riser_used[static_cast<std::size_t>(r)]) {
      continue;
    }
    pairing.riser_of_tread[static_cast<std::size_t>(t)] = r;
    pairing.riser_used[static_cast<std::size_t>(r)] = true;
  }
  pairing.front_is_nosing.assign(treads.size(), true);
  for (std::size_t t = 0; t < treads.size(); ++t) {
    const int r = pairing.riser_of_tread[t];
    if (r >= 0 && treads[t].low_edge.valid) {
      pairing.front_is_nosing[t] =
          std::abs(treads[t].low_edge.value - risers[static_cast<std::size_t>(r)].position) <=
          tolerance;
    }
  }
  return pairing;
}

NosingOffsets nosingOffsets(const MeasuredSurfaces& surfaces, const Pairing& pairing) {
  const std::vector<Surface>& treads = surfaces.treads;
  std::vector<double> overhangs, thicknesses;
  // The overhang's uncertainty: a grazing tread edge of one pair, shrinking with more pairs;
  // without pairs assume none, give or take the largest common overhang (2 cm).
  double edge_variance = 0.0;
  for (std::size_t t = 0; t < treads.size(); ++t) {
    const int r = pairing.riser_of_tread[t];
    if (r < 0) continue;
    const Surface& riser = surfaces.risers[static_cast<std::size_t>(r)];
    if (treads[t].low_edge.real() && pairing.front_is_nosing[t]) {
      overhangs.push_back(riser.position - treads[t].low_edge.value);
      edge_variance += std::pow(treads[t].low_edge.stddev, 2);
    }
    if (riser.high_edge.real()) thicknesses.push_back(treads[t].position - riser.high_edge.value);
  }
  NosingOffsets offsets;
  if (!overhangs.empty()) {
    offsets.overhang_stddev = std::sqrt(edge_variance) / static_cast<double>(overhangs.size());
  }
  offsets.overhang = overhangs.empty() ? 0.0 : upperMedian(overhangs);
  offsets.thickness = thicknesses.empty() ? 0.0 : upperMedian(thicknesses);
  if (overhangs.size() >= 2) offsets.spread = madSigma(overhangs);
  return offsets;
}

// True when the depth image shows the tread's plane going on in front of its front edge
// (kFrontProbe beyond it, across its width): at a nosing the surface ends and the rays there
// reach the riser or the step below, farther away.
bool surfaceGoesOnPastFront(const StairObservation& observation, const Surface& tread,
                            const Axes& axes) {
  if (observation.depth == nullptr || observation.depth->empty() || !tread.low_edge.real()) {
    return false;
  }
  double y_low = 0.0, y_high = 0.0;
  lateralRange(tread, y_low, y_high);
  const LevelProbe probe = probeLevelLine(observation, axes, tread.low_edge.value, kFrontProbe,
                                          y_low, y_high, tread.position);
  // Most probes past the image border: the edge lies within a probe of where the view ends
  // (depth labels stop a few rows short of it). Where the labels show risers, a nosing that
  // close to the border shows its riser below it; without one, the view ends the surface.
  if (observation.risers_labelled && probe.outside >= 2 * probe.samples / 3) return true;
  // Otherwise a third of the samples decide: near the camera the probe often falls on dropouts.
  return probe.valid >= probe.samples / 3 && probe.on_plane >= kFrontContinuesShare * probe.valid;
}

// False when the depth shows no floor at the riser's foot, in front of it: something nearer
// hides it (a table top in front of a sofa's front), or the rays pass where that floor would be
// (a table's apron hangs above the floor). The riser's bottom edge is then where it stops being
// seen, not where it meets the floor, and its rise is unknown.
bool riserFootSeen(const StairObservation& observation, const Surface& riser, const Axes& axes) {
  if (observation.depth == nullptr || observation.depth->empty() || !riser.low_edge.real()) {
    return true;
  }
  double y_low = 0.0, y_high = 0.0;
  lateralRange(riser, y_low, y_high);
  const LevelProbe probe = probeLevelLine(observation, axes, riser.position, kFootProbe, y_low,
                                          y_high, riser.low_edge.value, kFootHeightError);
  return !(probe.valid >= probe.samples / 3 &&
           probe.nearer + probe.farther >= kFootOffShare * probe.valid);
}

// A step per tread whose nosing is known: its front edge and its riser's plane less the
// overhang, by inverse variance (a tread seen at a grazing angle has a coarse edge, a riser a
// sharp plane).
void addTreadSteps(const StairObservation& observation, const Axes& axes,
                   const MeasuredSurfaces& surfaces, const Pairing& pairing,
                   const NosingOffsets& offsets, std::vector<StepBuild>& steps) {
  for (std::size_t t = 0; t < surfaces.treads.size(); ++t) {
    const Surface& tread = surfaces.treads[t];
    StepBuild step;
    step.tread = static_cast<int>(t);
    step.riser = pairing.riser_of_tread[t];
    step.height = tread.position;
    step.height_stddev = tread.position_stddev;
    double sum = 0.0, weights = 0.0;
    if (tread.low_edge.real() && pairing.front_is_nosing[t]) {
      const double var = std::pow(std::max(tread.low_edge.stddev, 1e-4), 2);
      sum += tread.low_edge.value / var;
      weights += 1.0 / var;
    }
    if (step.riser >= 0) {
      const Surface& riser = surfaces.risers[static_cast<std::size_t>(step.riser)];
      const double var = std::pow(std::hypot(riser.position_stddev, offsets.overhang_stddev), 2);
      sum += (riser.position - offsets.overhang) / std::max(var, 1e-8);
      weights += 1.0 / std::max(var, 1e-8);
    }
    // No nosing: the image border cuts the tread's front and no riser shows, so its nosing is
    // out of view and it is no step of the visible flight (its surface still fixed the axes).
    if (!(weights > 0.0)) continue;
    // Its front edge is only where the mask stops: the floor, not a step.
    if (step.riser < 0 && surfaceGoesOnPastFront(observation, tread, axes)) continue;
    if (step.riser >= 0) {
      step.riser_foot_seen =
          riserFootSeen(observation, surfaces.risers[static_cast<std::size_t>(step.riser)], axes);
    }
    step.nosing_x = sum / weights;
    step.nosing_stddev = 1.0 / std::sqrt(weights);
    step.nosing_valid = true;
    step.overhang_spread = offsets.spread;
    setLateral(step, tread);
    if (!std::isfinite(step.width) && step.riser >= 0) {
      setLateral(step, surfaces.risers[static_cast<std::size_t>(step.riser)]);
    }
    steps.push_back(step);
  }
}

// A riser alone places a step when its top edge was seen, or when the image border cuts it
// within a few centimetres of a full riser's height (the nosing is at the border; the step's
// height is then inferred from the typical riser).
void addRiserSteps(const StairModelParams& params, const StairObservation& observation,
                   const Axes& axes, const MeasuredSurfaces& surfaces, const Pairing& pairing,
                   const NosingOffsets& offsets, std::vector<StepBuild>& steps) {
  const std::vector<Surface>& risers = surfaces.risers;
  std::vector<double> riser_heights;
  for (const Surface& riser : risers) {
    if (riser.low_edge.real() && riser.high_edge.real()) {
      riser_heights.push_back(riser.high_edge.value - riser.low_edge.value);
    }
  }
  const double typical_height = riser_heights.empty() ? kNotEstimated : upperMedian(riser_heights);
  for (std::size_t r = 0; r < risers.size(); ++r) {
    const Surface& riser = risers[r];
    if (pairing.riser_used[r] || !riser.high_edge.valid) continue;
    // Seen whole and lower than half the smallest rise, it is no riser: a sliver such as a
    // tread board's front edge.
    if (riser.low_edge.real() && riser.high_edge.real() &&
        riser.high_edge.value - riser.low_edge.value < 0.5 * params.min_rise) {
      continue;
    }
    const bool top_cut = !riser.high_edge.real();
    if (top_cut && !(riser.low_edge.real() && std::isfinite(typical_height) &&
                     riser.high_edge.value - riser.low_edge.value >=
                         typical_height - std::max(kCutRiserTolerance, 0.1 * typical_height))) {
      continue;
    }
    StepBuild step;
    step.riser = static_cast<int>(r);
    step.height = (top_cut ? riser.low_edge.value + typical_height : riser.high_edge.value) +
                  offsets.thickness;
    step.height_measured = !top_cut;
    step.riser_foot_seen = riserFootSeen(observation, riser, axes);
    step.height_stddev = riser.high_edge.stddev;
    step.nosing_x = riser.position - offsets.overhang;
    step.nosing_stddev = std::hypot(riser.position_stddev, offsets.overhang_stddev);
    step.nosing_valid = true;
    step.overhang_spread = offsets.spread;
    setLateral(step, riser);
    steps.push_back(step);
  }
}

}  // namespace

void pairSteps(const StairModelParams& params, const StairObservation& observation,
               const Axes& axes, const MeasuredSurfaces& surfaces, std::vector<StepBuild>& steps) {
  steps.clear();
  const Pairing pairing = pairRisersWithTreads(params, surfaces);
  const NosingOffsets offsets = nosingOffsets(surfaces, pairing);
  addTreadSteps(observation, axes, surfaces, pairing, offsets, steps);
  addRiserSteps(params, observation, axes, surfaces, pairing, offsets, steps);
  std::sort(steps.begin(), steps.end(),
            [](const StepBuild& a, const StepBuild& b) { return a.height < b.height; });
}

}  // namespace stair_passes
}  // namespace stairnet
