#pragma once

#include <memory>
#include <mutex>
#include <string>

#include <sensor_msgs/Imu.h>
#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>

#include "stairnet/geometry/gravity_filter.hpp"
#include "stairnet/stair_perception.hpp"

namespace stairnet_ros {

// The frames of the 3D stair model, and where gravity comes from.
struct StairFrameParams {
  // Frame of the per-frame stair; the tracked one is in fixed_frame.
  std::string target_frame = "base_link";
  std::string fixed_frame = "odom";
  // Gravity is this frame's -z (a gravity-aligned frame: odom by REP 105; a legged robot's
  // base_link pitches and rolls as it walks); empty, or without tf to it, the target frame's.
  std::string gravity_frame = "odom";
  // How long a tf lookup at the image's stamp may wait (seconds).
  double tf_timeout = 0.05;
  // IMU fallback: the accelerometer low-passed with this time constant; samples older than
  // imu_max_age (seconds, against the image stamp) are not used.
  double imu_time_constant = 0.5;
  double imu_max_age = 1.0;
};

// Where "up" came from for a frame.
enum class GravitySource { kTf, kImu, kNone };
const char* gravitySourceName(GravitySource source);

// One frame's pose for StairPerception and where it came from.
struct FrameGeometry {
  // The per-frame stair's frame: the target frame with tf, else the camera's.
  std::string frame_id;
  stairnet::FramePose pose;
  GravitySource source = GravitySource::kNone;
  std::string tf_problem;        // why tf gave no pose or no gravity frame; empty when it did
  std::string tracking_problem;  // why there is no fixed_from_target (when tracking)
};

// Camera pose and gravity per image from tf (~target_frame, ~gravity_frame, ~fixed_frame), else
// from the IMU's low-passed accelerometer (GravityFilter), else none: the camera frame, up
// from the treads. imuCallback() runs on a ROS callback thread, lookup() on the inference
// thread.
class FramePoseSource {
 public:
  // tf may be null (then the IMU or the camera frame is used). track: look up the fixed frame.
  FramePoseSource(StairFrameParams params, std::shared_ptr<tf2_ros::Buffer> tf, bool track);

  const StairFrameParams& params() const { return params_; }

  void imuCallback(const sensor_msgs::ImuConstPtr& imu);
  // For an image of `camera_header` (frame_id: the depth optical frame).
  FrameGeometry lookup(const std_msgs::Header& camera_header) const;

 private:
  // Up from the IMU when its reading is fresh (geometry.source becomes kImu).
  void gravityFromImu(const std_msgs::Header& camera_header, FrameGeometry& geometry) const;
  // fixed_from_target from tf, or the tracking problem.
  void fixedFrameFromTf(const std_msgs::Header& camera_header, FrameGeometry& geometry) const;

  StairFrameParams params_;
  std::shared_ptr<tf2_ros::Buffer> tf_;
  bool track_;
  mutable std::mutex imu_mutex_;
  stairnet::GravityFilter imu_gravity_;
};

}  // namespace stairnet_ros
