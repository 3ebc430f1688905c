#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <utility>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <std_msgs/Header.h>

#include "stairnet/stair_perception.hpp"
#include "stairnet_ros/frame_pose_source.hpp"

namespace stairnet_ros {

// The 3D stair model's last frame for the "stair geometry" diagnostics: where gravity came
// from, tf, tracking, footholds, the depth surfaces, timing. record() runs on the inference
// thread, diagnose() on the diagnostics one.
class StairModelStatus {
 public:
  explicit StairModelStatus(StairFrameParams frames) : frames_(std::move(frames)) {}

  // After each frame the stair model ran on; logs a tracker reset (time jumped back).
  void record(const std_msgs::Header& camera_header, const FrameGeometry& geometry,
              const stairnet::FrameResult& result, const stairnet::StairPerception& perception);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) const;

  // How often an image stamp earlier than the previous one reset the tracker.
  std::uint64_t timeJumpResets() const;

 private:
  const StairFrameParams frames_;
  mutable std::mutex mutex_;
  GravitySource source_ = GravitySource::kNone;
  std::string tf_problem_;
  std::string tracking_problem_;
  std::string foothold_problem_;
  std::string depth_problem_;  // why the last frame had no depth surfaces
  stairnet::SurfaceSource surface_source_ = stairnet::SurfaceSource::kNetwork;
  double geometry_ms_ = 0.0;
  std::uint32_t track_id_ = 0;
  std::size_t tracks_ = 0;
  std::uint64_t frames_seen_ = 0;
  ros::Time last_stamp_;  // the previous image's, for the reset's warning
  std::uint64_t time_jump_resets_ = 0;
};

}  // namespace stairnet_ros
