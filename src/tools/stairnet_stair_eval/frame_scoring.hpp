#pragma once

// stairnet_stair_eval's scoring of one frame against its ground truth: the truth, the errors of
// an estimate, and where the published cloud points lie.

#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "eval_statistics.hpp"
#include "scene_dump.hpp"
#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/surface_cloud.hpp"
#include "stairnet/synth/frame_generator.hpp"

namespace stairnet {
namespace eval {

// The frame's truth: its visible steps (at least min_pixels pixels of their surfaces) and the
// distances to the nosings.
Truth groundTruth(const synth::SyntheticFrame& frame, int min_pixels);

// The errors of `estimate` (in the frame's world frame) against the truth.
FrameResult compare(const synth::SyntheticFrame& frame, const Truth& truth,
                    const StairEstimate& estimate, double geometry_ms);

// Which true steps the estimate's steps lie on (nearest nosing in x and z; "?" when none is
// within 5 cm), beside the visible ones: shows whether a count is off at an end or inside.
std::string stepMatches(const synth::SyntheticFrame& frame, const Truth& truth,
                        const StairEstimate& estimate);

// Published cloud points on ground-truth pixels of their class, per class (slot 0 riser, 1
// tread).
struct CloudPrecision {
  long long on_truth[2] = {0, 0};
  long long on_background[2] = {0, 0};  // ... on no stair surface (floor, walls)
  long long total[2] = {0, 0};

  void add(const SurfaceClouds& clouds, const cv::Mat& truth_mask);
  CloudPrecision& operator+=(const CloudPrecision& other);
  double percent(int slot) const {
    return total[slot] > 0 ? 100.0 * static_cast<double>(on_truth[slot]) / total[slot] : NAN;
  }
};

}  // namespace eval
}  // namespace stairnet
