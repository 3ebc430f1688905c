// StairNetNodelet's input watchdog (missing or never-synchronizing inputs, ROS time jumping
// back) and its diagnostics.
#include <string>

#include "stairnet_ros/stair_net_nodelet.hpp"

namespace stairnet_ros {

void StairNetNodelet::restartInputsAfterTimeJump() {
  const ros::Time now = ros::Time::now();
  const bool jumped_back = !last_ros_now_.isZero() && now < last_ros_now_;
  const double jump_s = jumped_back ? (last_ros_now_ - now).toSec() : 0.0;
  last_ros_now_ = now;
  if (!jumped_back) return;
  // A looped or restarted bag (tf's listener clears its buffer alike): the synchronizer's
  // queues hold images of the future; new policies start empty. The 3D stair model resets its
  // tracker on the first earlier image stamp.
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    if (subscribed_) unsubscribeInputs();
    createSynchronizer();
  }
  NODELET_WARN("ROS time jumped back by %.3f s: input synchronizer reset", jump_s);
  connectCb();
}

void StairNetNodelet::watchInputs(const ros::SteadyTimerEvent& /*event*/) {
  guarded("input watchdog", [this] {
    restartInputsAfterTimeJump();
    bool subscribed;
    {
      std::lock_guard<std::mutex> lock(connect_mutex_);
      subscribed = subscribed_;
    }
    // Every 2 s: which inputs arrived, and did they ever synchronize?
    constexpr int kTicksPerCheck = 4;
    ++watchdog_ticks_;
    if (subscribed && watchdog_ticks_ % kTicksPerCheck == 0) {
      const std::uint64_t color = color_arrivals_.load(), depth = depth_arrivals_.load(),
                          info = info_arrivals_.load(), synced = synced_frames_.load();
      const bool color_seen = color > watched_color_;
      const bool depth_seen = !params_.use_depth || depth > watched_depth_;
      const bool info_seen = info > watched_info_;
      const bool any_seen = color > watched_color_ || depth > watched_depth_ || info_seen;
      std::string problem;
      if (any_seen && !color_seen) {
        problem = color_topic_ + ": no images for 2 s while other inputs arrive";
      } else if (any_seen && !depth_seen) {
        problem = depth_topic_ + ": no depth images for 2 s while other inputs arrive";
      } else if (any_seen && !info_seen) {
        problem = info_topic_ + ": no CameraInfo for 2 s while images arrive (missing camera_info)";
      } else if (any_seen && synced == watched_synced_) {
        problem = "inputs arrive but never synchronize: stamps of " + color_topic_ + ", " +
                  (params_.use_depth ? depth_topic_ + ", " : std::string()) + info_topic_ +
                  (params_.exact_sync ? " are not identical (~exact_sync is true)"
                                      : " are too far apart for ApproximateTime");
      }
      if (!problem.empty()) {
        statistics_.problem(stairnet::NodeStatistics::Problem::kInput, problem);
        NODELET_ERROR_THROTTLE(5.0, "%s", problem.c_str());
      }
      watched_color_ = color;
      watched_depth_ = depth;
      watched_info_ = info;
      watched_synced_ = synced;
    }
    // force_update at our own (steady) 1 Hz: Updater::update() paces itself with ROS time,
    // which stands still while a bag is paused or over.
    if (watchdog_ticks_ % 2 == 0) {
      updater_->force_update();
    }
  });
}

void StairNetNodelet::diagnoseModel(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(model_mutex_);
  status.add("model path", params_.model_path);
  status.add("requested device", params_.device);
  switch (model_state_) {
    case ModelState::kLoading:
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "loading " + params_.model_path);
      break;
    case ModelState::kFailed:
      status.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                     "model not loaded: " + model_status_);
      break;
    case ModelState::kLoaded:
      status.add("device", stairnet::computeDeviceName(model_info_.device));
      status.add("input size", model_info_.input_size);
      status.addf("grid", "%dx%d", model_info_.grid_rows, model_info_.grid_cols);
      status.add("width", model_info_.width);
      if (!device_warning_.empty()) {
        status.add("device warning", device_warning_);
        status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "model loaded: " + device_warning_);
      } else {
        status.summary(
            diagnostic_msgs::DiagnosticStatus::OK,
            std::string("model loaded on ") + stairnet::computeDeviceName(model_info_.device));
      }
      break;
  }
}

void StairNetNodelet::diagnoseProcessing(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const stairnet::NodeStatistics::Snapshot stats = statistics_.snapshot();
  bool subscribed;
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    subscribed = subscribed_;
  }
  status.add("subscribed to inputs", subscribed);
  status.addf("input rate (Hz)", "%.2f", stats.input_rate);
  status.addf("processed rate (Hz)", "%.2f", stats.processed_rate);
  status.add("frames in", stats.frames_in);
  status.add("frames processed", stats.frames_processed);
  status.add("frames dropped", stats.frames_dropped);
  status.add("frames rejected", stats.frames_rejected);
  status.add("frames with stairs", stats.frames_with_stairs);
  status.addf("median latency (ms)", "%.1f", stats.median_latency_ms);
  status.addf("median node time (ms)", "%.1f", stats.median_processing_ms);
  using Problem = stairnet::NodeStatistics::Problem;
  status.add("input problem", stats.problems[static_cast<int>(Problem::kInput)]);
  status.add("depth problem", stats.problems[static_cast<int>(Problem::kDepth)]);
  status.add("processing problem", stats.problems[static_cast<int>(Problem::kProcessing)]);
  status.addf("seconds without input", "%.1f", stats.seconds_without_input);
  std::string inputs = color_topic_ + ", ";
  if (params_.use_depth) inputs += depth_topic_ + ", ";
  inputs += info_topic_;
  // A camera or bag that stops while outputs are subscribed is worth a warning after this long.
  constexpr double kNoInputWarnSeconds = 3.0;
  const stairnet::ProcessingSummary summary =
      stairnet::summariseProcessing(stats, anyOutputSubscribed(), kNoInputWarnSeconds, inputs);
  using Level = stairnet::ProcessingSummary::Level;
  status.summary(summary.level == Level::kError  ? diagnostic_msgs::DiagnosticStatus::ERROR
                 : summary.level == Level::kWarn ? diagnostic_msgs::DiagnosticStatus::WARN
                                                 : diagnostic_msgs::DiagnosticStatus::OK,
                 summary.message);
}

}  // namespace stairnet_ros
