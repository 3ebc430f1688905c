#pragma once

#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/geometry/stair_model.hpp"

namespace stairnet {

// A fused stair of at most this many steps that the depth confirms nowhere may be what a ramp, a
// seat, a shelf or a landing's edge gives the network: it needs the depth-only evidence, and a
// drop-off the depth shows past it may replace it.
constexpr int kMaxUnconfirmedFusedSteps = 3;

// Steps of `chosen` that `other` found at the same place (nosing centres within a sixth of the
// chosen stair's smaller step dimension, at least 3 cm) become kBoth, the others `own`; the
// stair's source and confidence follow (docs/stair_model.md, Evidence).
void markEvidence(const StairEstimate& other, EvidenceSource own, StairEstimate& chosen);

// The fused model from the network's and the depth's estimates of one frame (the depth's is
// plausible or empty; have_depth: the depth could be used at all). The depth's stair replaces
// the network's where the network has none, climbs the other way, has fewer steps, or ends in a
// step no stair has (a rise outside min_rise..max_rise) that the depth does not confirm; a
// short network stair the depth confirms nowhere needs the depth-only evidence (and, ascending,
// a step showing its riser and its tread; descending, a landing whose free fit is level), and
// where it lacks it the depth's stair (if any) stands.
void fuseStairEstimates(const StairEstimate& network, const StairEstimate& depth, bool have_depth,
                        const StairModelParams& params, StairEstimate& fused);

}  // namespace stairnet
