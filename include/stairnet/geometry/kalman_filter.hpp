#pragma once

#include <cmath>

#include <Eigen/Core>

namespace stairnet {

// A one-dimensional random-walk Kalman filter: the tracked quantity is constant in the fixed
// frame but may drift (odometry drift, a wrong early estimate) by process_variance per second.
struct ScalarKalman {
  bool initialised = false;
  double mean = 0.0;
  double variance = 0.0;
  int rejected_in_row = 0;

  void reset(double value, double value_variance) {
    initialised = true;
    rejected_in_row = 0;
    mean = value;
    variance = value_variance;
  }
  void predict(double process_variance_per_s, double dt) {
    if (initialised && dt > 0.0) variance += process_variance_per_s * dt;
  }
  // Innovation over its standard deviation (the gate's test value) before the update.
  double normalisedInnovation(double value, double value_variance) const;
  // Fuses one measurement; the first initialises the filter.
  void update(double value, double value_variance);
  // update() unless the measurement is more than gate_sigmas off; after max_rejections
  // rejections in a row outlying measurements are fused as if they lay on the gate, so the
  // filter moves towards them by a bounded step each (the track may have had it wrong).
  // Returns whether the measurement was fused.
  bool gatedUpdate(double value, double value_variance, double gate_sigmas, int max_rejections);
  double stddev() const { return std::sqrt(variance); }
};

// The same for a point in the horizontal plane, measured one direction at a time (a nosing is
// sharp along the climbing direction, sideways only when both its ends were seen).
struct PlanarKalman {
  bool initialised = false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();

  void reset(const Eigen::Vector2d& value, double value_variance) {
    initialised = true;
    mean = value;
    covariance = value_variance * Eigen::Matrix2d::Identity();
  }
  void predict(double process_variance_per_s, double dt) {
    if (initialised && dt > 0.0)
      covariance += process_variance_per_s * dt * Eigen::Matrix2d::Identity();
  }
  // Fuses a measurement of direction . point (direction a unit vector).
  void updateAlong(const Eigen::Vector2d& direction, double value, double value_variance);
  double varianceAlong(const Eigen::Vector2d& direction) const {
    return direction.dot(covariance * direction);
  }
};

}  // namespace stairnet
