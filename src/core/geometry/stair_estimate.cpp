#include "stairnet/geometry/stair_estimate.hpp"

#include <cmath>

namespace stairnet {

const char* stairDirectionName(StairDirection direction) {
  switch (direction) {
    case StairDirection::kAscending:
      return "ascending";
    case StairDirection::kDescending:
      return "descending";
    case StairDirection::kUnknown:
      break;
  }
  return "unknown";
}

const char* evidenceSourceName(EvidenceSource source) {
  switch (source) {
    case EvidenceSource::kNetwork:
      return "network";
    case EvidenceSource::kDepth:
      return "depth";
    case EvidenceSource::kBoth:
      return "both";
    case EvidenceSource::kNone:
      break;
  }
  return "none";
}

void StairEstimate::clear() {
  std::vector<StairStepEstimate> kept;
  kept.swap(steps);
  kept.clear();
  *this = StairEstimate();
  // Keep the steps' capacity, so a reused estimate does not reallocate every frame.
  steps.swap(kept);
}

void StairEstimate::clearKeepingGravity() {
  const bool gravity = gravity_aligned;
  clear();
  gravity_aligned = gravity;
}

StairEstimate transformEstimate(const StairEstimate& estimate,
                                const Eigen::Isometry3d& new_from_old, bool recompute_distance) {
  StairEstimate result = estimate;
  result.stair_pose = new_from_old * estimate.stair_pose;
  if (estimate.drop_off) {
    result.drop_edge_start = new_from_old * estimate.drop_edge_start;
    result.drop_edge_end = new_from_old * estimate.drop_edge_end;
  }
  for (StairStepEstimate& step : result.steps) {
    step.nosing_start = new_from_old * step.nosing_start;
    step.nosing_end = new_from_old * step.nosing_end;
    step.tread_plane = step.tread_plane.transformed(new_from_old);
    step.riser_plane = step.riser_plane.transformed(new_from_old);
  }
  if (recompute_distance && estimate.detected) {
    result.distance_to_first_step =
        std::abs(result.climbDirection().dot(result.stair_pose.translation()));
  }
  return result;
}

}  // namespace stairnet
