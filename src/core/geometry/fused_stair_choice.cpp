#include "stairnet/geometry/fused_stair_choice.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/geometry/stair_plausibility.hpp"

namespace stairnet {
namespace {

// An end step of the network's (the first or the last) that the depth did not find and whose
// measured rise no stair has: a floor patch labelled tread a few millimetres above the floor.
// (Inside a flight such a rise is a misplaced nosing, not a step too many.)
bool hasImpossibleUnconfirmedEndStep(const StairEstimate& marked, const StairModelParams& params) {
  const auto impossible = [&](const StairStepEstimate& s) {
    return s.source != EvidenceSource::kBoth && std::isfinite(s.rise) &&
           (s.rise < params.min_rise || s.rise > params.max_rise);
  };
  return !marked.steps.empty() &&
         (impossible(marked.steps.front()) || impossible(marked.steps.back()));
}

// Seen from below, a step under the camera shows its riser and its tread: an ascent none of
// whose steps shows both is a seat's back beside its seat, or a shelf's front and top.
bool ascentWithoutCompleteStep(const StairEstimate& stair) {
  return stair.direction == StairDirection::kAscending &&
         std::none_of(stair.steps.begin(), stair.steps.end(),
                      [](const StairStepEstimate& s) { return s.has_riser && s.has_tread; });
}

// Seen from above, the landing the robot looks from is the nearest tread and level (its free
// fit within kMaxLevelTreadTiltDeg); a sliver at the image's bottom whose fit stands vertical is
// no landing, and the surface behind it is the landing of a drop-off seen from further back.
bool descentFromUnlevelLanding(const StairEstimate& stair) {
  if (stair.direction != StairDirection::kDescending || stair.steps.empty()) return false;
  const StairStepEstimate& landing = stair.steps.front();
  return landing.has_tread && !(std::isfinite(landing.tread_tilt_deg) &&
                                landing.tread_tilt_deg <= kMaxLevelTreadTiltDeg);
}

}  // namespace

void markEvidence(const StairEstimate& other, EvidenceSource own, StairEstimate& chosen) {
  const double step_size =
      std::min(finiteOr(chosen.mean_rise, 0.17), finiteOr(chosen.mean_run, 0.28));
  const double match = std::max(0.03, step_size / 6.0);
  int both = 0;
  for (StairStepEstimate& step : chosen.steps) {
    step.source = own;
    if (!other.detected) continue;
    for (const StairStepEstimate& candidate : other.steps) {
      if ((candidate.nosingCentre() - step.nosingCentre()).norm() <= match) {
        step.source = EvidenceSource::kBoth;
        ++both;
        break;
      }
    }
  }
  chosen.source = both > 0 ? EvidenceSource::kBoth : own;
  // One source's stair is less certain than one both confirm.
  const double share = chosen.steps.empty()
                           ? 0.0
                           : static_cast<double>(both) / static_cast<double>(chosen.steps.size());
  chosen.confidence = std::clamp(chosen.confidence * (0.7 + 0.3 * share), 0.0, 1.0);
}

void fuseStairEstimates(const StairEstimate& network, const StairEstimate& depth, bool have_depth,
                        const StairModelParams& params, StairEstimate& fused) {
  const auto take_depth = [&] {
    fused = depth;
    markEvidence(network, EvidenceSource::kDepth, fused);
  };
  if (depth.detected &&
      (!network.detected || network.step_count == 0 || network.direction != depth.direction ||
       depth.step_count > network.step_count)) {
    take_depth();
    return;
  }
  fused = network;
  if (!fused.detected) return;
  markEvidence(depth, EvidenceSource::kNetwork, fused);
  if (depth.detected && hasImpossibleUnconfirmedEndStep(fused, params)) {
    take_depth();
    return;
  }
  // A short stair of the network's (what a ramp, a seat or a shelf gives it) that the depth
  // confirms nowhere needs the evidence a depth-only one needs: consistent rises and runs, or
  // a curb's riser and tread; ascending, a step that shows both; descending, a level landing.
  // (Longer flights often have an end step off at 2-3 m.) Where it
  // lacks it, a stair the depth found there instead is the better one (at 2-3 m the two
  // flights' nosings may lie more than the evidence match apart).
  if (have_depth && fused.step_count > 0 && fused.step_count <= kMaxUnconfirmedFusedSteps &&
      fused.source != EvidenceSource::kBoth &&
      (!depthStairIsPlausible(fused, params) || ascentWithoutCompleteStep(fused) ||
       descentFromUnlevelLanding(fused))) {
    if (depth.detected) {
      take_depth();
    } else {
      fused.clearKeepingGravity();
    }
  }
}

}  // namespace stairnet
