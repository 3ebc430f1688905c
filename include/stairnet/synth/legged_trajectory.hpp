#pragma once

#include <Eigen/Geometry>

#include "stairnet/synth/scene_parameters.hpp"

namespace stairnet {
namespace synth {

constexpr double kGravity = 9.80665;  // m/s^2

// How a legged robot walks up (or down) the flight.
struct GaitParameters {
  double speed = 0.35;             // m/s along the stair axis once under way
  double acceleration_time = 1.0;  // s to reach about full speed
  double body_height = 0.45;     // base_link above the walking surface (the nosing line on stairs)
  double gait_frequency = 2.0;   // Hz: the body bobs once per step
  double bob_amplitude = 0.015;  // m
  double roll_amplitude_deg = 1.5;   // sway at half the gait frequency
  double pitch_amplitude_deg = 1.0;  // at the gait frequency
  double yaw_amplitude_deg = 1.0;
  double lateral_sway = 0.01;   // m
  double slope_follow = 0.7;    // fraction of the flight's slope the body pitches by
  double start_distance = 3.0;  // horizontal distance from the base to the first nosing at t = 0
  double lateral_offset = 0.0;  // stair-frame y of the path
  double heading_offset_deg = 0.0;
};

struct ImuSample {
  double time = 0.0;
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     // rad/s, IMU frame
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // specific force, m/s^2
};

// A smooth walk along the stair axis: speeding up from rest, climbing (or descending) with the
// body following the nosing line, then stopping on the landing (or the lower floor) before its
// wall. Odom is the base's start pose dropped to the floor (x = start heading, z up).
class LeggedTrajectory {
 public:
  LeggedTrajectory(const StairShape& stair, StairDirection direction, const GaitParameters& gait);

  Eigen::Isometry3d stairFromBase(double time) const;
  Eigen::Isometry3d odomFromBase(double time) const;
  const Eigen::Isometry3d& stairFromOdom() const { return stair_from_odom_; }
  // Distance walked along the axis at `time`.
  double distance(double time) const;
  // Height of the walking envelope (floor, nosing line, landing) at stair-frame x.
  double groundHeight(double x) const;
  // An ideal IMU at base_from_imu: gravity plus motion, by central differences.
  ImuSample imu(double time, const Eigen::Isometry3d& base_from_imu) const;

 private:
  StairShape stair_;
  GaitParameters gait_;
  double direction_sign_;  // +1 walking up the flight (+x), -1 down
  double start_x_;
  double max_distance_;
  double base_heading_;
  Eigen::Isometry3d stair_from_odom_;
};

}  // namespace synth
}  // namespace stairnet
