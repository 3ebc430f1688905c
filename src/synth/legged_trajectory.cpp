#include "stairnet/synth/legged_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace synth {

namespace {

constexpr double kRadians = M_PI / 180.0;

// Smooth minimum / maximum (log-sum-exp with width k): no kinks, so the IMU sees no spikes.
double smoothMin(double a, double b, double k) {
  return std::min(a, b) - k * std::log1p(std::exp(-std::fabs(a - b) / k));
}
double smoothMax(double a, double b, double k) { return -smoothMin(-a, -b, k); }

}  // namespace

LeggedTrajectory::LeggedTrajectory(const StairShape& stair, StairDirection direction,
                                   const GaitParameters& gait)
    : stair_(stair), gait_(gait) {
  const StairLayout layout(stair);
  const int top = stair.step_count;
  const bool ascending = direction == StairDirection::kAscending;
  direction_sign_ = ascending ? 1.0 : -1.0;
  start_x_ = ascending ? -gait.start_distance : layout.nosingX(top) + gait.start_distance;
  // Stop about a metre before the far wall (the camera sits ahead of the base).
  const double beyond = ascending ? stair.landing_depth - 1.0 : stair.lower_floor_depth - 1.0;
  max_distance_ = gait.start_distance + layout.nosingX(top) + std::max(0.0, beyond);
  base_heading_ = (ascending ? 0.0 : M_PI) + gait.heading_offset_deg * kRadians;
  stair_from_odom_ = Eigen::Translation3d(start_x_, gait.lateral_offset, groundHeight(start_x_)) *
                     Eigen::AngleAxisd(base_heading_, Eigen::Vector3d::UnitZ());
}

double LeggedTrajectory::distance(double time) const {
  const double ramp = gait_.acceleration_time;
  // At rest at t = 0 and tending to full speed; even in time, so it is smooth at t = 0 too.
  const double free = gait_.speed * (std::sqrt(time * time + ramp * ramp) - ramp);
  return std::max(0.0, smoothMin(free, max_distance_, 0.1));
}

double LeggedTrajectory::groundHeight(double x) const {
  const StairLayout layout(stair_);
  const double along_nosings = x * stair_.rise / stair_.run;
  const double k = 0.03;
  return smoothMin(smoothMax(along_nosings, layout.floorHeight(), k),
                   layout.treadHeight(stair_.step_count), k);
}

Eigen::Isometry3d LeggedTrajectory::stairFromBase(double time) const {
  const double x = start_x_ + direction_sign_ * distance(time);
  const double phase = 2.0 * M_PI * gait_.gait_frequency * time;
  const double y = gait_.lateral_offset + gait_.lateral_sway * std::sin(0.5 * phase);
  const double z = groundHeight(x) + gait_.body_height + gait_.bob_amplitude * std::sin(phase);
  const double h = 1e-3;
  const double slope =
      direction_sign_ * (groundHeight(x + h) - groundHeight(x - h)) / (2.0 * h);  // along heading
  const double pitch = -gait_.slope_follow * std::atan(slope) +
                       gait_.pitch_amplitude_deg * kRadians * std::sin(phase + 0.5);
  const double roll = gait_.roll_amplitude_deg * kRadians * std::sin(0.5 * phase + 0.3);
  const double yaw = base_heading_ + gait_.yaw_amplitude_deg * kRadians * std::sin(0.5 * phase);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  pose.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  return pose;
}

Eigen::Isometry3d LeggedTrajectory::odomFromBase(double time) const {
  return stair_from_odom_.inverse() * stairFromBase(time);
}

ImuSample LeggedTrajectory::imu(double time, const Eigen::Isometry3d& base_from_imu) const {
  const double h = 1e-3;
  const Eigen::Isometry3d before = stairFromBase(time - h) * base_from_imu;
  const Eigen::Isometry3d now = stairFromBase(time) * base_from_imu;
  const Eigen::Isometry3d after = stairFromBase(time + h) * base_from_imu;
  const Eigen::Vector3d acceleration =
      (after.translation() - 2.0 * now.translation() + before.translation()) / (h * h);
  // World-frame angular velocity from the rotation over [t - h, t + h].
  const Eigen::AngleAxisd turn(after.linear() * before.linear().transpose());
  const Eigen::Vector3d omega_world = turn.axis() * (turn.angle() / (2.0 * h));
  ImuSample sample;
  sample.time = time;
  sample.angular_velocity = now.linear().transpose() * omega_world;
  sample.linear_acceleration =
      now.linear().transpose() * (acceleration + Eigen::Vector3d(0.0, 0.0, kGravity));
  return sample;
}

}  // namespace synth
}  // namespace stairnet
