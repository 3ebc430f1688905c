#include "stairnet_ros/frame_pose_source.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <utility>

#include <tf2_eigen/tf2_eigen.h>

namespace stairnet_ros {
namespace {

// tf2's lookups with a timeout wait on ROS time, which stands still while a bag is paused or
// over: a transform that never comes would block the inference thread (and unloading) for good.
// This waits at most `timeout_s` of wall time, then throws tf2's error.
geometry_msgs::TransformStamped lookupWithin(const tf2_ros::Buffer& tf, const std::string& target,
                                             const std::string& source, const ros::Time& stamp,
                                             double timeout_s) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s));
  while (!tf.canTransform(target, source, stamp) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return tf.lookupTransform(target, source, stamp);
}

}  // namespace

const char* gravitySourceName(GravitySource source) {
  switch (source) {
    case GravitySource::kTf:
      return "tf";
    case GravitySource::kImu:
      return "imu";
    case GravitySource::kNone:
      break;
  }
  return "none";
}

FramePoseSource::FramePoseSource(StairFrameParams params, std::shared_ptr<tf2_ros::Buffer> tf,
                                 bool track)
    : params_(std::move(params)),
      tf_(std::move(tf)),
      track_(track),
      imu_gravity_(params_.imu_time_constant) {}

void FramePoseSource::imuCallback(const sensor_msgs::ImuConstPtr& imu) {
  const Eigen::Vector3d accel(imu->linear_acceleration.x, imu->linear_acceleration.y,
                              imu->linear_acceleration.z);
  std::lock_guard<std::mutex> lock(imu_mutex_);
  imu_gravity_.add(accel, imu->header.stamp.toSec(), imu->header.frame_id);
}

FrameGeometry FramePoseSource::lookup(const std_msgs::Header& camera_header) const {
  FrameGeometry geometry;
  geometry.frame_id = camera_header.frame_id;
  geometry.pose.time = camera_header.stamp.toSec();
  const std::string& target = params_.target_frame;
  if (tf_) {
    try {
      const geometry_msgs::TransformStamped t = lookupWithin(
          *tf_, target, camera_header.frame_id, camera_header.stamp, params_.tf_timeout);
      geometry.frame_id = target;
      geometry.pose.target_from_camera = tf2::transformToEigen(t);
      geometry.pose.gravity = -Eigen::Vector3d::UnitZ();
      geometry.source = GravitySource::kTf;
      const std::string& gravity_frame = params_.gravity_frame;
      if (!gravity_frame.empty() && gravity_frame != target) {
        const std::string fallback = "gravity from " + target + "'s -z: ";
        // A gravity frame tf has never heard of (a robot without odometry) costs no wait.
        if (!tf_->_frameExists(gravity_frame)) {
          geometry.tf_problem = fallback + "tf has no frame " + gravity_frame;
        } else {
          try {
            const geometry_msgs::TransformStamped g =
                lookupWithin(*tf_, target, gravity_frame, camera_header.stamp, params_.tf_timeout);
            geometry.pose.gravity = -(tf2::transformToEigen(g).linear() * Eigen::Vector3d::UnitZ());
          } catch (const tf2::TransformException& error) {
            geometry.tf_problem =
                fallback + "no tf " + target + " <- " + gravity_frame + ": " + error.what();
          }
        }
      }
    } catch (const tf2::TransformException& error) {
      geometry.tf_problem =
          "no tf " + target + " <- " + camera_header.frame_id + ": " + error.what();
    }
  } else {
    geometry.tf_problem = "tf disabled";
  }
  if (geometry.source == GravitySource::kNone) gravityFromImu(camera_header, geometry);
  // The tracker works in the fixed frame: only with tf (IMU gravity has no odometry).
  if (track_) fixedFrameFromTf(camera_header, geometry);
  return geometry;
}

void FramePoseSource::gravityFromImu(const std_msgs::Header& camera_header,
                                     FrameGeometry& geometry) const {
  std::lock_guard<std::mutex> lock(imu_mutex_);
  if (imu_gravity_.freshAt(geometry.pose.time, params_.imu_max_age)) {
    // The accelerometer reads the reaction to gravity: up. Its frame's rotation to the camera
    // from tf when there is one, else the D435i's IMU frames share the optical orientation.
    Eigen::Matrix3d camera_from_imu = Eigen::Matrix3d::Identity();
    if (tf_ && imu_gravity_.frame() != camera_header.frame_id) {
      try {
        camera_from_imu =
            tf2::transformToEigen(
                tf_->lookupTransform(camera_header.frame_id, imu_gravity_.frame(), ros::Time(0)))
                .linear();
      } catch (const tf2::TransformException&) {
      }
    }
    geometry.pose.gravity = -(camera_from_imu * imu_gravity_.acceleration()).normalized();
    geometry.source = GravitySource::kImu;
  }
}

void FramePoseSource::fixedFrameFromTf(const std_msgs::Header& camera_header,
                                       FrameGeometry& geometry) const {
  const std::string& target = params_.target_frame;
  if (geometry.source != GravitySource::kTf) {
    geometry.tracking_problem = "tracking needs tf " + params_.fixed_frame + " <- " + target;
    return;
  }
  try {
    geometry.pose.fixed_from_target = tf2::transformToEigen(
        lookupWithin(*tf_, params_.fixed_frame, target, camera_header.stamp, params_.tf_timeout));
  } catch (const tf2::TransformException& error) {
    geometry.tracking_problem =
        "no tf " + params_.fixed_frame + " <- " + target + ": " + error.what();
  }
}

}  // namespace stairnet_ros
