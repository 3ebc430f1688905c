#pragma once

#include <string>

#include <Eigen/Core>

namespace stairnet {

// "Up" from an accelerometer: a first-order low-pass of its readings. Walking shakes the
// accelerometer, gravity stays. A resting accelerometer reads the reaction to gravity, so the
// filtered vector points up, in the accelerometer's frame. Not thread-safe.
class GravityFilter {
 public:
  // time_constant_s: the low-pass's time constant (at least 1 ms is used).
  explicit GravityFilter(double time_constant_s = 0.5) : time_constant_s_(time_constant_s) {}

  double timeConstant() const { return time_constant_s_; }

  // One reading (m/s^2) taken at time_s (seconds) in `frame`. A non-finite reading or one below
  // 1 m/s^2 (free fall) holds no "up" and is dropped: returns false. The first reading, and
  // the first after the frame changed, replace the filtered value; later ones move it by
  // 1 - exp(-dt / time constant) of the difference (dt: seconds since the previous reading,
  // 0 when time went backwards).
  bool add(const Eigen::Vector3d& acceleration, double time_s, const std::string& frame);

  bool empty() const { return !have_value_; }
  // The filtered acceleration (up, m/s^2), its frame and the time of its last reading.
  const Eigen::Vector3d& acceleration() const { return acceleration_; }
  const std::string& frame() const { return frame_; }
  double time() const { return time_s_; }
  // A value whose last reading is at most max_age_s from time_s (either side).
  bool freshAt(double time_s, double max_age_s) const;

 private:
  double time_constant_s_;
  bool have_value_ = false;
  Eigen::Vector3d acceleration_ = Eigen::Vector3d::Zero();
  std::string frame_;
  double time_s_ = 0.0;
};

}  // namespace stairnet
