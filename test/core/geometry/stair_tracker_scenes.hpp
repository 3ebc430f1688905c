#pragma once

// A stair in the fixed frame and noisy per-frame detections of it, for the tracker's tests.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "stairnet/geometry/stair_tracker.hpp"

namespace stairnet {
namespace test {

// A stair in the fixed frame: lattice step k's nosing centre at origin + k (run, rise) along
// the climbing direction `yaw`.
struct WorldStair {
  Eigen::Vector3d origin = Eigen::Vector3d(3.0, 1.0, 0.0);
  double yaw = 0.4;
  double rise = 0.17;
  double run = 0.28;
  double width = 1.1;
  int steps = 6;  // lattice 0 .. steps - 1

  Eigen::Vector3d climb() const { return {std::cos(yaw), std::sin(yaw), 0.0}; }
  Eigen::Vector3d lateral() const { return Eigen::Vector3d::UnitZ().cross(climb()); }
  Eigen::Vector3d nosing(int k) const {
    return origin + k * run * climb() + k * rise * Eigen::Vector3d::UnitZ();
  }
};

// A per-frame estimate of steps first..last (walking order ascending), with Gaussian noise of
// `sigma` on every nosing coordinate, rise, run and width, and the climbing direction turned by
// yaw noise.
inline StairEstimate observe(const WorldStair& stair, int first, int last, double sigma,
                             std::mt19937& rng, bool width_seen = true) {
  std::normal_distribution<double> noise(0.0, sigma);
  StairEstimate e;
  e.detected = true;
  e.gravity_aligned = true;
  e.confidence = 0.8;
  e.direction = StairDirection::kAscending;
  const double yaw = stair.yaw + noise(rng) * 0.1;
  const Eigen::Vector3d climb(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(climb);
  for (int k = first; k <= last; ++k) {
    StairStepEstimate step;
    step.index = k - first;
    const Eigen::Vector3d centre =
        stair.nosing(k) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    step.rise = stair.rise + noise(rng);
    step.run = k < last ? stair.run + noise(rng) : kNotEstimated;
    step.width = width_seen ? stair.width + noise(rng) : kNotEstimated;
    step.rise_stddev = step.run_stddev = step.width_stddev = sigma;
    const double half = 0.5 * (width_seen ? step.width : 0.6);
    step.nosing_start = centre - half * lateral;
    step.nosing_end = centre + half * lateral;
    step.height = centre.z() - stair.nosing(first).z();
    e.steps.push_back(step);
  }
  e.step_count = static_cast<int>(e.steps.size());
  e.mean_rise = stair.rise + noise(rng) / std::sqrt(e.step_count);
  e.mean_run = stair.run + noise(rng) / std::sqrt(e.step_count);
  e.width = width_seen ? stair.width + noise(rng) : kNotEstimated;
  e.mean_rise_stddev = e.mean_run_stddev = sigma / std::sqrt(e.step_count);
  e.width_stddev = sigma;
  e.stair_pose.linear().col(0) = climb;
  e.stair_pose.linear().col(1) = lateral;
  e.stair_pose.linear().col(2) = Eigen::Vector3d::UnitZ();
  e.stair_pose.translation() = e.steps.front().nosingCentre();
  return e;
}

inline double standardDeviation(const std::vector<double>& values) {
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double sum = 0.0;
  for (double v : values) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

// The same stair with its lattice half a step off (a wrong first estimate from far away):
// detections of the real stair do not fit it.
inline WorldStair halfAStepOff(const WorldStair& stair) {
  WorldStair off = stair;
  off.origin += 0.5 * stair.run * stair.climb() + Eigen::Vector3d(0.0, 0.0, 0.5 * stair.rise);
  return off;
}

// Feeds `frames` detections of steps 0-2 of `stair`, 0.1 s apart from t = 0; the id it got.
inline std::uint32_t establish(StairTracker& tracker, const WorldStair& stair, int frames,
                               std::mt19937& rng) {
  std::uint32_t id = 0;
  for (int frame = 0; frame < frames; ++frame) {
    id = tracker.update(observe(stair, 0, 2, 0.003, rng), 0.1 * frame, Eigen::Vector3d::Zero());
  }
  return id;
}

}  // namespace test
}  // namespace stairnet
