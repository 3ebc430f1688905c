#include "stairnet/geometry/gravity_filter.hpp"

#include <algorithm>
#include <cmath>

namespace stairnet {

bool GravityFilter::add(const Eigen::Vector3d& acceleration, double time_s,
                        const std::string& frame) {
  if (!acceleration.allFinite() || acceleration.norm() < 1.0) return false;
  if (!have_value_ || frame != frame_) {
    acceleration_ = acceleration;
  } else {
    const double dt = std::max(0.0, time_s - time_s_);
    const double alpha = 1.0 - std::exp(-dt / std::max(1e-3, time_constant_s_));
    acceleration_ += alpha * (acceleration - acceleration_);
  }
  frame_ = frame;
  time_s_ = time_s;
  have_value_ = true;
  return true;
}

bool GravityFilter::freshAt(double time_s, double max_age_s) const {
  return have_value_ && std::abs(time_s - time_s_) <= max_age_s;
}

}  // namespace stairnet
