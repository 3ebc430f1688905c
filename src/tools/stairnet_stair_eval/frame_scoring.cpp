#include "frame_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "stairnet/class_mask.hpp"
#include "stairnet/synth/stair_geometry.hpp"
#include "stairnet/synth/visible_steps.hpp"

namespace stairnet {
namespace eval {
namespace {

// Distance from p to the segment ab.
double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// The true step an estimated step lies on: the nearest nosing in stair-frame x and z, when
// within max_error (metres); 0 when none.
int matchStep(const synth::SyntheticFrame& frame, const Truth& truth, const StairStepEstimate& step,
              double max_error) {
  const synth::StairLayout layout(frame.geometry.shape);
  const Eigen::Vector3d nosing =
      truth.stair_from_world * (0.5 * (step.nosing_start + step.nosing_end));
  int best = 0;
  for (int k = 1; k <= frame.geometry.shape.step_count; ++k) {
    const double e = std::hypot(nosing.x() - layout.nosingX(k), nosing.z() - layout.treadHeight(k));
    if (e < max_error) {
      max_error = e;
      best = k;
    }
  }
  return best;
}

}  // namespace

Truth groundTruth(const synth::SyntheticFrame& frame, int min_pixels) {
  Truth truth;
  truth.stair_from_world = frame.geometry.world_from_stair.inverse();
  const int steps = frame.geometry.shape.step_count;
  const synth::StairLayout layout(frame.geometry.shape);
  const Eigen::Vector3d camera = frame.world_from_camera.translation();
  truth.nosing_distance.assign(static_cast<std::size_t>(steps) + 1, NAN);
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector3d a =
        frame.geometry.world_from_stair *
        Eigen::Vector3d(layout.nosingX(k), -layout.halfWidth(), layout.treadHeight(k));
    const Eigen::Vector3d b =
        frame.geometry.world_from_stair *
        Eigen::Vector3d(layout.nosingX(k), layout.halfWidth(), layout.treadHeight(k));
    truth.nosing_distance[static_cast<std::size_t>(k)] = segmentDistance(camera, a, b);
  }
  truth.visible = synth::visibleSteps(frame, min_pixels);
  for (int k : truth.visible) {
    if (truth.nosing_distance[static_cast<std::size_t>(k)] <= eval::kNearRange) ++truth.near_steps;
  }
  return truth;
}

eval::FrameResult compare(const synth::SyntheticFrame& frame, const Truth& truth,
                          const StairEstimate& estimate, double geometry_ms) {
  eval::FrameResult r;
  const synth::StairShape& shape = frame.geometry.shape;
  r.distance = frame.parameters.camera.distance;
  r.gt_ascending = frame.geometry.direction == synth::StairDirection::kAscending;
  r.gt_visible_steps = static_cast<int>(truth.visible.size());
  r.detected = estimate.detected;
  r.steps = estimate.step_count;
  // Near count: an estimated step on a true one takes that step's distance (a nosing placed a
  // few centimetres off must not move a step across the range's edge), others their own.
  r.gt_near_steps = truth.near_steps;
  for (const StairStepEstimate& step : estimate.steps) {
    const int k = matchStep(frame, truth, step, 0.5 * std::min(shape.rise, shape.run));
    const double distance = k > 0 ? truth.nosing_distance[static_cast<std::size_t>(k)]
                                  : segmentDistance(frame.world_from_camera.translation(),
                                                    step.nosing_start, step.nosing_end);
    if (distance <= eval::kNearRange) ++r.near_steps;
  }
  r.geometry_ms = geometry_ms;
  r.direction_right = estimate.direction ==
                      (r.gt_ascending ? StairDirection::kAscending : StairDirection::kDescending);
  r.rise_error = std::abs(estimate.mean_rise - shape.rise);
  r.run_error = std::abs(estimate.mean_run - shape.run);
  r.width_error = std::abs(estimate.width - shape.width);
  // Origin against the nearest true nosing (stair-frame x and z; the lateral centre depends on
  // how much of the width is in view).
  const Eigen::Vector3d origin = truth.stair_from_world * estimate.stair_pose.translation();
  const synth::StairLayout layout(shape);
  r.nosing_error = NAN;
  for (int k = 1; k <= shape.step_count; ++k) {
    const double e = std::hypot(origin.x() - layout.nosingX(k), origin.z() - layout.treadHeight(k));
    if (!(e >= r.nosing_error)) r.nosing_error = e;
  }
  const Eigen::Vector3d climb = truth.stair_from_world.linear() * estimate.climbDirection();
  r.yaw_error_deg = std::abs(std::atan2(climb.y(), climb.x())) * 180.0 / M_PI;
  return r;
}

std::string stepMatches(const synth::SyntheticFrame& frame, const Truth& truth,
                        const StairEstimate& estimate) {
  std::string text = "visible";
  for (int k : truth.visible) text += " " + std::to_string(k);
  text += " | found";
  for (const StairStepEstimate& step : estimate.steps) {
    const int k = matchStep(frame, truth, step, 0.05);
    text += k > 0 ? " " + std::to_string(k) : " ?";
  }
  return text;
}

void CloudPrecision::add(const SurfaceClouds& clouds, const cv::Mat& truth_mask) {
  const auto count = [&](const std::vector<cv::Point>& pixels, SurfaceClass surface, int slot) {
    for (const cv::Point& p : pixels) {
      const std::uint8_t truth = truth_mask.at<std::uint8_t>(p);
      on_truth[slot] += truth == surface;
      on_background[slot] += truth != kRiser && truth != kTread;
    }
    total[slot] += static_cast<long long>(pixels.size());
  };
  count(clouds.riser_pixels, kRiser, 0);
  count(clouds.tread_pixels, kTread, 1);
}

CloudPrecision& CloudPrecision::operator+=(const CloudPrecision& other) {
  for (int slot = 0; slot < 2; ++slot) {
    on_truth[slot] += other.on_truth[slot];
    on_background[slot] += other.on_background[slot];
    total[slot] += other.total[slot];
  }
  return *this;
}

}  // namespace eval
}  // namespace stairnet
