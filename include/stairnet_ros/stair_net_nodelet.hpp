#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>
#include <boost/thread/recursive_mutex.hpp>

#include "stairnet/debug_overlay.hpp"
#include "stairnet/depth_lookup.hpp"
#include "stairnet/latest_frame_slot.hpp"
#include "stairnet/node_statistics.hpp"
#include "stairnet/pipeline.hpp"
#include "stairnet_ros/StairNetConfig.h"
#include "stairnet_ros/image_input.hpp"
#include "stairnet_ros/line_markers.hpp"
#include "stairnet_ros/stair_geometry_stage.hpp"
#include "stairnet_ros/stair_model_message.hpp"

namespace stairnet_ros {

// ROS adapter around stairnet::Pipeline (all algorithms live in stairnet_core). Subscribes to
// rgb/image + depth/image + depth/camera_info (or rgb/image + rgb/camera_info with
// ~enable_depth: false) only while an output has subscribers, hands the newest frame to an
// inference thread of its own and publishes ~stair_model, ~tracked_stair_model, ~markers,
// ~riser_points, ~tread_points, ~debug_image and ~depth_estimate with the input image's stamp.
// With depth, the 3D stair model (StairGeometryStage) completes ~stair_model and ~markers.
// The README lists every topic and parameter.
class StairNetNodelet : public nodelet::Nodelet {
 public:
  StairNetNodelet() = default;
  ~StairNetNodelet() override;

 private:
  using Image = sensor_msgs::Image;
  using CameraInfo = sensor_msgs::CameraInfo;
  using ApproxRgbdPolicy =
      message_filters::sync_policies::ApproximateTime<Image, Image, CameraInfo>;
  using ExactRgbdPolicy = message_filters::sync_policies::ExactTime<Image, Image, CameraInfo>;
  using ApproxRgbPolicy = message_filters::sync_policies::ApproximateTime<Image, CameraInfo>;
  using ExactRgbPolicy = message_filters::sync_policies::ExactTime<Image, CameraInfo>;

  // Parameters read once at start-up (the thresholds are in StairNetConfig).
  struct StartupParams {
    std::string model_path;
    std::string device = "cpu";
    bool allow_device_fallback = true;  // as documented: a missing GPU is not fatal
    bool use_depth = true;
    bool exact_sync = false;
    int queue_size = 5;
    std::string image_transport = "raw";
    std::string depth_image_transport = "raw";
    StairModelParams stair_model;
    LineMarkerParams markers;
  };

  // One synchronized, validated input frame. The images share the messages' buffers.
  struct InputFrame {
    cv_bridge::CvImageConstPtr color;
    cv_bridge::CvImageConstPtr depth;  // null in RGB-only mode
    stairnet::ColorOrder order = stairnet::ColorOrder::kRGB;
    stairnet::PinholeIntrinsics depth_intrinsics;
    std_msgs::Header header;  // the colour image's: every output carries its stamp
  };

  enum class ModelState { kLoading, kLoaded, kFailed };

  void onInit() override;
  void readStartupParams();
  void advertiseOutputs();
  // The synchronizer policy (again after a jump back in time: empty queues).
  void createSynchronizer();
  void countArrivals();
  // Watchdog: when ROS time went backwards since the last call, resets the synchronizer.
  void restartInputsAfterTimeJump();

  // Lazy subscription: called whenever an output gains or loses a subscriber.
  void connectCb();
  bool anyOutputSubscribed() const;
  void subscribeInputs();
  void unsubscribeInputs();
  // A compressed payload that does not decode: logged and reported as an input problem.
  void compressedInputError(const std::string& topic_and_reason);

  void rgbdCallback(const sensor_msgs::ImageConstPtr& color,
                    const sensor_msgs::ImageConstPtr& depth,
                    const sensor_msgs::CameraInfoConstPtr& info);
  void rgbCallback(const sensor_msgs::ImageConstPtr& color,
                   const sensor_msgs::CameraInfoConstPtr& info);
  void enqueue(InputFrame frame);
  void reject(const std::string& reason);

  void workerLoop();
  void loadModel();
  void processFrame(const InputFrame& frame);
  void applyPendingParams();
  void reconfigureFootholds(StairNetConfig& config);

  void reconfigure(StairNetConfig& config, uint32_t level);
  void watchInputs(const ros::SteadyTimerEvent& event);
  void diagnoseModel(diagnostic_updater::DiagnosticStatusWrapper& status);
  void diagnoseProcessing(diagnostic_updater::DiagnosticStatusWrapper& status);

  // Runs `body`, turning any exception into a logged processing problem: nothing thrown by a
  // callback may reach (and kill) the nodelet manager.
  template <typename Body>
  void guarded(const char* where, Body&& body);

  StartupParams params_;
  std::string color_topic_, depth_topic_, info_topic_;

  // Outputs. The publishers' (un)subscribe callbacks run on the manager's threads and may be
  // queued while the nodelet unloads: they track `alive_`, which the destructor releases first,
  // so a late callback is skipped instead of running on a destroyed nodelet.
  boost::shared_ptr<int> alive_ = boost::make_shared<int>(0);
  std::mutex connect_mutex_;
  bool shutting_down_ = false;  // set by the destructor: connectCb subscribes nothing after it
  std::unique_ptr<image_transport::ImageTransport> image_transport_;
  std::unique_ptr<image_transport::ImageTransport> private_image_transport_;
  ros::Publisher model_pub_, tracked_pub_, markers_pub_, riser_pub_, tread_pub_;
  ros::Publisher footholds_pub_, step_labels_pub_;
  image_transport::Publisher debug_pub_, depth_estimate_pub_;

  // Inputs (subscribed only while an output has subscribers).
  bool subscribed_ = false;
  // compressed / compressedDepth without the plugins are decoded by these themselves.
  ImageInput color_sub_{ImageInput::Kind::kColor}, depth_sub_{ImageInput::Kind::kDepth};
  message_filters::Subscriber<CameraInfo> info_sub_;
  ros::Subscriber imu_sub_;  // gravity for the stair model when tf has none
  std::unique_ptr<message_filters::Synchronizer<ApproxRgbdPolicy>> approx_rgbd_sync_;
  std::unique_ptr<message_filters::Synchronizer<ExactRgbdPolicy>> exact_rgbd_sync_;
  std::unique_ptr<message_filters::Synchronizer<ApproxRgbPolicy>> approx_rgb_sync_;
  std::unique_ptr<message_filters::Synchronizer<ExactRgbPolicy>> exact_rgb_sync_;
  // Arrivals per input before synchronization, to name a missing or never-matching input.
  std::atomic<std::uint64_t> color_arrivals_{0}, depth_arrivals_{0}, info_arrivals_{0};
  std::uint64_t watched_color_ = 0, watched_depth_ = 0, watched_info_ = 0, watched_synced_ = 0;
  std::atomic<std::uint64_t> synced_frames_{0};
  int watchdog_ticks_ = 0;
  ros::Time last_ros_now_;  // the watchdog's previous look at the ROS clock

  // Inference thread and what it owns.
  stairnet::LatestFrameSlot<InputFrame> slot_;
  std::thread worker_;
  std::unique_ptr<stairnet::Pipeline> pipeline_;
  stairnet::Detection detection_;
  stairnet::DepthLookup depth_lookup_;
  stairnet::DebugOverlay overlay_;
  // The last published clouds, filled again once nobody holds them (reusableMessage).
  boost::shared_ptr<sensor_msgs::PointCloud2> riser_message_, tread_message_;
  // The 3D stair model (null with ~stair_geometry: false). tf is listened to from start-up:
  // bags publish /tf_static once, at their start.
  std::shared_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<StairGeometryStage> geometry_;
  bool depth_estimate_enabled_ = false;

  // Model state, for connectCb and diagnostics.
  mutable std::mutex model_mutex_;
  ModelState model_state_ = ModelState::kLoading;
  std::string model_status_;
  std::string device_warning_;
  stairnet::ModelInfo model_info_;

  // Thresholds from dynamic_reconfigure, applied by the inference thread before its next frame.
  std::mutex params_mutex_;
  stairnet::PostProcessParams pending_post_;
  bool pending_publish_color_ = true;
  StairNetConfig pending_config_;  // the step limits of the last accepted change
  // The last accepted configuration: a rejected change (an empty range) reverts to it.
  std::optional<StairNetConfig> accepted_config_;
  stairnet::SurfaceSource pending_surface_source_ = stairnet::SurfaceSource::kNetwork;
  bool params_changed_ = false;
  // The foothold margins last accepted (an invalid change is refused and these stay).
  stairnet::FootholdParams accepted_footholds_;
  bool footholds_changed_ = false;
  bool publish_color_ = true;  // inference thread's copy
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<StairNetConfig>> reconfigure_server_;

  stairnet::NodeStatistics statistics_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::SteadyTimer diagnostics_timer_;
};

}  // namespace stairnet_ros
