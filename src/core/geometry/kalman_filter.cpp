#include "stairnet/geometry/kalman_filter.hpp"

#include <algorithm>

namespace stairnet {

double ScalarKalman::normalisedInnovation(double value, double value_variance) const {
  if (!initialised) return 0.0;
  return std::abs(value - mean) / std::sqrt(variance + value_variance);
}

void ScalarKalman::update(double value, double value_variance) {
  if (!std::isfinite(value) || !(value_variance > 0.0)) return;
  if (!initialised) {
    reset(value, value_variance);
    return;
  }
  const double gain = variance / (variance + value_variance);
  mean += gain * (value - mean);
  variance *= 1.0 - gain;
}

void PlanarKalman::updateAlong(const Eigen::Vector2d& direction, double value,
                               double value_variance) {
  if (!initialised || !std::isfinite(value) || !(value_variance > 0.0)) return;
  const Eigen::Vector2d spread = covariance * direction;
  const double innovation_variance = direction.dot(spread) + value_variance;
  const Eigen::Vector2d gain = spread / innovation_variance;
  mean += gain * (value - direction.dot(mean));
  covariance -= gain * spread.transpose();
  covariance = 0.5 * (covariance + covariance.transpose()).eval();
}

bool ScalarKalman::gatedUpdate(double value, double value_variance, double gate_sigmas,
                               int max_rejections) {
  if (!std::isfinite(value) || !(value_variance > 0.0)) return false;
  if (initialised && normalisedInnovation(value, value_variance) > gate_sigmas) {
    if (rejected_in_row < max_rejections) {
      ++rejected_in_row;
      return false;
    }
    // Disagreement that persists: fused as if it were exactly at the gate (a Huber-type
    // update), so the filter walks towards it by a bounded step per measurement instead of
    // jumping. If the filter had it wrong it gets there in a few frames; a run of bad
    // measurements moves it little.
    const double innovation = value - mean;
    update(value, std::max(value_variance,
                           innovation * innovation / (gate_sigmas * gate_sigmas) - variance));
    return true;
  }
  rejected_in_row = 0;
  update(value, value_variance);
  return true;
}

}  // namespace stairnet
