#include "stairnet_ros/stair_model_status.hpp"

#include <sstream>

#include <ros/console.h>

namespace stairnet_ros {
namespace {

std::string footholdProblem(const stairnet::FrameResult& result,
                            const stairnet::FootholdParams& params) {
  if (!result.footholds_leave_no_region) return {};
  std::ostringstream text;
  text << "foothold margins leave no region on any of the " << result.footholds.size()
       << " steps: ~foothold_front_margin " << params.front_margin << " + ~foothold_back_margin "
       << params.back_margin << " m (+ " << params.sigma_k
       << " sigma, ~foothold_sigma_k) or ~foothold_side_margin " << params.side_margin
       << " m are too large for these treads";
  return text.str();
}

}  // namespace

void StairModelStatus::record(const std_msgs::Header& camera_header, const FrameGeometry& geometry,
                              const stairnet::FrameResult& result,
                              const stairnet::StairPerception& perception) {
  if (result.tracker_reset) {
    // A looped or restarted bag: the tracks belonged to a time that has not happened yet.
    ROS_WARN(
        "stair geometry: image stamp %.3f s is %.3f s before the previous one (time jumped "
        "back): tracker reset",
        camera_header.stamp.toSec(), (last_stamp_ - camera_header.stamp).toSec());
  }
  const stairnet::PerceptionTimings& t = result.timings;
  std::lock_guard<std::mutex> lock(mutex_);
  last_stamp_ = camera_header.stamp;
  if (result.tracker_reset) {
    ++time_jump_resets_;
    track_id_ = 0;
  }
  source_ = geometry.source;
  tf_problem_ = geometry.tf_problem;
  tracking_problem_ =
      result.tracking == stairnet::TrackingState::kOff ? std::string() : geometry.tracking_problem;
  if (result.tracking == stairnet::TrackingState::kTracked) track_id_ = result.track_id;
  foothold_problem_ = footholdProblem(result, perception.params().footholds);
  depth_problem_ = result.depth_surface_problem;
  surface_source_ = perception.params().model.surface_source;
  geometry_ms_ = t.stair_model_ms + t.footholds_ms + t.cloud_filter_ms + t.tracking_ms;
  tracks_ = perception.tracker().trackCount();
  ++frames_seen_;
}

std::uint64_t StairModelStatus::timeJumpResets() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return time_jump_resets_;
}

void StairModelStatus::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) const {
  std::lock_guard<std::mutex> lock(mutex_);
  using diagnostic_msgs::DiagnosticStatus;
  if (frames_seen_ == 0) {
    status.summary(DiagnosticStatus::OK, "no frame yet");
  } else if (source_ == GravitySource::kNone) {
    status.summary(DiagnosticStatus::WARN,
                   "no gravity (no tf to " + frames_.target_frame +
                       ", no recent IMU): stair geometry in the camera frame, up from the treads");
  } else if (surface_source_ == stairnet::SurfaceSource::kDepth && !depth_problem_.empty()) {
    status.summary(DiagnosticStatus::WARN, "no depth-only stair: " + depth_problem_);
  } else if (!tracking_problem_.empty()) {
    status.summary(DiagnosticStatus::WARN, tracking_problem_);
  } else {
    status.summary(DiagnosticStatus::OK, std::string("gravity from ") + gravitySourceName(source_));
  }
  if (!foothold_problem_.empty()) status.mergeSummary(DiagnosticStatus::WARN, foothold_problem_);
  status.add("gravity source", gravitySourceName(source_));
  status.add("gravity frame",
             frames_.gravity_frame.empty() ? frames_.target_frame : frames_.gravity_frame);
  status.add("target frame", frames_.target_frame);
  status.add("fixed frame", frames_.fixed_frame);
  if (!tf_problem_.empty()) status.add("tf", tf_problem_);
  status.add("surface source", stairnet::surfaceSourceName(surface_source_));
  if (!depth_problem_.empty()) status.add("depth surfaces", depth_problem_);
  status.add("geometry ms", geometry_ms_);
  status.add("tracked stair id", track_id_);
  status.add("tracks", tracks_);
  status.add("tracker resets (time jumped back)", time_jump_resets_);
}

}  // namespace stairnet_ros
