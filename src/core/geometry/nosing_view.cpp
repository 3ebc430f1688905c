#include "stairnet/geometry/nosing_view.hpp"

#include <algorithm>
#include <cmath>

namespace stairnet {
namespace {

constexpr int kSegmentSamples = 9;
// A nosing this close to the border (pixels) is not seen as a line.
constexpr double kNosingMarginPx = 2.0;

}  // namespace

bool segmentInView(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& target_from_camera,
                   const Eigen::Vector3d& start, const Eigen::Vector3d& end, double margin_px) {
  const Eigen::Isometry3d camera_from_target = target_from_camera.inverse();
  for (int s = 0; s < kSegmentSamples; ++s) {
    const double t = s / (kSegmentSamples - 1.0);
    const Eigen::Vector3d p = camera_from_target * ((1.0 - t) * start + t * end);
    if (!(p.z() > 0.0)) continue;
    const double u = intrinsics.fx * p.x() / p.z() + intrinsics.cx;
    const double v = intrinsics.fy * p.y() / p.z() + intrinsics.cy;
    if (u >= margin_px && v >= margin_px && u < intrinsics.width - margin_px &&
        v < intrinsics.height - margin_px) {
      return true;
    }
  }
  return false;
}

int dropFarStepsWithNosingOutOfView(const PinholeIntrinsics& intrinsics,
                                    const Eigen::Isometry3d& target_from_camera,
                                    StairEstimate& estimate) {
  if (!estimate.detected || estimate.direction != StairDirection::kAscending ||
      !std::isfinite(estimate.mean_rise) || !intrinsics.valid()) {
    return 0;
  }
  int dropped = 0;
  while (estimate.steps.size() >= 2) {
    const StairStepEstimate& last = estimate.steps.back();
    const StairStepEstimate& below = estimate.steps[estimate.steps.size() - 2];
    // A riser whose top edge the estimator did not take for its own (NaN height) was already
    // judged by it; one it did may have its top at the border.
    if (last.has_tread || !std::isfinite(last.riser_height)) break;
    const double lift = std::max(0.0, below.height + estimate.mean_rise - last.height);
    const Eigen::Vector3d up = lift * estimate.up();
    if (!last.nosing_start.allFinite() || !last.nosing_end.allFinite() ||
        segmentInView(intrinsics, target_from_camera, last.nosing_start + up, last.nosing_end + up,
                      kNosingMarginPx)) {
      break;
    }
    estimate.riser_point_count -= last.riser_point_count;
    estimate.steps.pop_back();
    ++dropped;
  }
  if (dropped > 0) estimate.step_count = static_cast<int>(estimate.steps.size());
  return dropped;
}

}  // namespace stairnet
