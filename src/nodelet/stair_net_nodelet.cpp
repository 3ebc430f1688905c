#include "stairnet_ros/stair_net_nodelet.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <utility>

#include <ros/package.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/image_encodings.h>
#include <visualization_msgs/MarkerArray.h>
#include <boost/make_shared.hpp>
#include <boost/weak_ptr.hpp>
#include <pluginlib/class_list_macros.hpp>

#include "stairnet/cpu_stopwatch.hpp"
#include "stairnet/stopwatch.hpp"
#include "stairnet_ros/StairModel.h"
#include "stairnet_ros/cloud_message.hpp"
#include "stairnet_ros/input_checks.hpp"
#include "stairnet_ros/limit_pairs.hpp"
#include "stairnet_ros/parameter_reader.hpp"
#include "stairnet_ros/stair_model_parameters.hpp"

namespace stairnet_ros {
namespace {}  // namespace

void StairNetNodelet::processingProblem(const std::string& text) {
  statistics_.problem(stairnet::NodeStatistics::Problem::kProcessing, text);
  NODELET_ERROR_THROTTLE(2.0, "%s", text.c_str());
}

// Unloading runs on a manager thread while frames may still arrive, the worker may be in the
// middle of a frame or of loading the model, and subscriber (dis)connections may be queued.
// The order matters: stop callbacks into `this`, then the worker, then let members go.
StairNetNodelet::~StairNetNodelet() {
  // Queued (un)subscribe callbacks are skipped from now on; one that is running holds a
  // reference until it returns, so wait for those.
  const boost::weak_ptr<int> alive = alive_;
  alive_.reset();
  while (!alive.expired()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  diagnostics_timer_.stop();  // waits for a running watchInputs()
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    shutting_down_ = true;  // the worker's connectCb() after loading must not subscribe again
    if (subscribed_) {
      unsubscribeInputs();  // waits for running input callbacks
    }
  }
  slot_.close();
  if (worker_.joinable()) {
    worker_.join();
  }
  // No callback can reach `this` any more; the publishers go with the members.
  model_pub_.shutdown();
  tracked_pub_.shutdown();
  markers_pub_.shutdown();
  footholds_pub_.shutdown();
  step_labels_pub_.shutdown();
  riser_pub_.shutdown();
  tread_pub_.shutdown();
  debug_pub_.shutdown();
  depth_estimate_pub_.shutdown();
}

void StairNetNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  readStartupParams();

  color_topic_ = nh.resolveName("rgb/image");
  depth_topic_ = nh.resolveName("depth/image");
  info_topic_ = nh.resolveName(params_.use_depth ? "depth/camera_info" : "rgb/camera_info");

  // The server reads the thresholds from the parameter server (config/stairnet.yaml) and calls
  // reconfigure() once before returning, so pending_post_ holds them before the model loads.
  reconfigure_server_ =
      std::make_unique<dynamic_reconfigure::Server<StairNetConfig>>(reconfigure_mutex_, private_nh);
  reconfigure_server_->setCallback(
      [this](StairNetConfig& config, uint32_t level) { reconfigure(config, level); });

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, private_nh, getName());
  updater_->setHardwareID("stairnet:" + params_.model_path);
  updater_->add("model", this, &StairNetNodelet::diagnoseModel);
  updater_->add("processing", this, &StairNetNodelet::diagnoseProcessing);
  // The 3D stair model needs the clouds: none in RGB-only mode.
  StairFrameParams frames;
  readStairModelParams(private_nh, perception_params_, frames);
  if (perception_params_.stair_model && params_.use_depth) {
    tf_buffer_ = std::make_shared<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    poses_ = std::make_unique<FramePoseSource>(frames, tf_buffer_, perception_params_.track);
    stair_status_ = std::make_unique<StairModelStatus>(frames);
    updater_->add("stair geometry", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
      stair_status_->diagnose(status);
    });
  } else {
    perception_params_.stair_model = false;
  }
  // A steady timer: diagnostics and the input watchdog keep running while a bag's clock pauses.
  diagnostics_timer_ =
      private_nh.createSteadyTimer(ros::WallDuration(0.5), &StairNetNodelet::watchInputs, this);

  image_transport_ = std::make_unique<image_transport::ImageTransport>(nh);
  private_image_transport_ = std::make_unique<image_transport::ImageTransport>(private_nh);
  createSynchronizer();
  countArrivals();
  advertiseOutputs();

  // Loading a model takes seconds; the manager's load service must not wait for it.
  worker_ = std::thread([this] { workerLoop(); });
}

void StairNetNodelet::createSynchronizer() {
  const int queue = params_.queue_size;
  if (params_.use_depth) {
    if (params_.exact_sync) {
      exact_rgbd_sync_ = std::make_unique<message_filters::Synchronizer<ExactRgbdPolicy>>(
          ExactRgbdPolicy(queue), color_sub_, depth_sub_, info_sub_);
      exact_rgbd_sync_->registerCallback(&StairNetNodelet::rgbdCallback, this);
    } else {
      approx_rgbd_sync_ = std::make_unique<message_filters::Synchronizer<ApproxRgbdPolicy>>(
          ApproxRgbdPolicy(queue), color_sub_, depth_sub_, info_sub_);
      approx_rgbd_sync_->registerCallback(&StairNetNodelet::rgbdCallback, this);
    }
  } else if (params_.exact_sync) {
    exact_rgb_sync_ = std::make_unique<message_filters::Synchronizer<ExactRgbPolicy>>(
        ExactRgbPolicy(queue), color_sub_, info_sub_);
    exact_rgb_sync_->registerCallback(&StairNetNodelet::rgbCallback, this);
  } else {
    approx_rgb_sync_ = std::make_unique<message_filters::Synchronizer<ApproxRgbPolicy>>(
        ApproxRgbPolicy(queue), color_sub_, info_sub_);
    approx_rgb_sync_->registerCallback(&StairNetNodelet::rgbCallback, this);
  }
  const ImageInput::ErrorCallback on_error = [this](const std::string& text) {
    compressedInputError(text);
  };
  color_sub_.setErrorCallback(on_error);
  depth_sub_.setErrorCallback(on_error);
}

void StairNetNodelet::countArrivals() {
  // Counted before synchronization, so the watchdog can say which input is missing.
  color_sub_.registerCallback(
      [this](const sensor_msgs::ImageConstPtr&) { color_arrivals_.fetch_add(1); });
  depth_sub_.registerCallback(
      [this](const sensor_msgs::ImageConstPtr&) { depth_arrivals_.fetch_add(1); });
  info_sub_.registerCallback(
      [this](const sensor_msgs::CameraInfoConstPtr&) { info_arrivals_.fetch_add(1); });
}

void StairNetNodelet::advertiseOutputs() {
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  const ros::SubscriberStatusCallback connect = [this](const ros::SingleSubscriberPublisher&) {
    connectCb();
  };
  const image_transport::SubscriberStatusCallback image_connect =
      [this](const image_transport::SingleSubscriberPublisher&) { connectCb(); };
  // Holding the lock keeps connectCb from seeing half-initialized publishers.
  std::lock_guard<std::mutex> lock(connect_mutex_);
  model_pub_ = private_nh.advertise<StairModel>("stair_model", 5, connect, connect, alive_);
  // Outputs that need depth (3D lines, clouds) or the tracker exist only where they can be
  // published: an advertised topic that never carries a message misleads subscribers.
  if (params_.use_depth) {
    markers_pub_ = private_nh.advertise<visualization_msgs::MarkerArray>("markers", 5, connect,
                                                                         connect, alive_);
    riser_pub_ =
        private_nh.advertise<sensor_msgs::PointCloud2>("riser_points", 5, connect, connect, alive_);
    tread_pub_ =
        private_nh.advertise<sensor_msgs::PointCloud2>("tread_points", 5, connect, connect, alive_);
  }
  if (poses_) {
    footholds_pub_ = private_nh.advertise<visualization_msgs::MarkerArray>("footholds", 5, connect,
                                                                           connect, alive_);
    step_labels_pub_ = private_nh.advertise<visualization_msgs::MarkerArray>(
        "step_labels", 5, connect, connect, alive_);
  }
  if (poses_ && perception_params_.track) {
    tracked_pub_ =
        private_nh.advertise<StairModel>("tracked_stair_model", 5, connect, connect, alive_);
  }
  debug_pub_ =
      private_image_transport_->advertise("debug_image", 2, image_connect, image_connect, alive_);
  depth_estimate_pub_ = private_image_transport_->advertise("depth_estimate", 2, image_connect,
                                                            image_connect, alive_);
}

bool StairNetNodelet::anyOutputSubscribed() const {
  return model_pub_.getNumSubscribers() > 0 || tracked_pub_.getNumSubscribers() > 0 ||
         markers_pub_.getNumSubscribers() > 0 || footholds_pub_.getNumSubscribers() > 0 ||
         riser_pub_.getNumSubscribers() > 0 || tread_pub_.getNumSubscribers() > 0 ||
         debug_pub_.getNumSubscribers() > 0 || depth_estimate_pub_.getNumSubscribers() > 0 ||
         step_labels_pub_.getNumSubscribers() > 0;
}

void StairNetNodelet::connectCb() {
  guarded("connectCb", [this] {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    bool model_ready;
    {
      std::lock_guard<std::mutex> model_lock(model_mutex_);
      model_ready = model_state_ == ModelState::kLoaded;
    }
    const bool wanted = !shutting_down_ && model_ready && anyOutputSubscribed();
    if (wanted && !subscribed_) {
      try {
        subscribeInputs();
        statistics_.clearLasting(stairnet::NodeStatistics::Problem::kInput);
      } catch (const std::exception& error) {
        // Lasts until a later subscription succeeds: diagnostics keep saying why nothing runs.
        const std::string text = std::string("inputs not subscribed: ") + error.what();
        statistics_.setLasting(stairnet::NodeStatistics::Problem::kInput, text);
        NODELET_ERROR("%s", text.c_str());
      }
    } else if (!wanted && subscribed_) {
      unsubscribeInputs();
    }
    statistics_.inputsSubscribed(subscribed_);
  });
}

void StairNetNodelet::subscribeInputs() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  const int queue = params_.queue_size;
  const image_transport::TransportHints color_hints(params_.image_transport, ros::TransportHints(),
                                                    private_nh, "image_transport");
  color_sub_.subscribe(*image_transport_, nh, "rgb/image", queue, color_hints, "~image_transport");
  if (params_.use_depth) {
    const image_transport::TransportHints depth_hints(
        params_.depth_image_transport, ros::TransportHints(), private_nh, "depth_image_transport");
    try {
      depth_sub_.subscribe(*image_transport_, nh, "depth/image", queue, depth_hints,
                           "~depth_image_transport");
    } catch (...) {
      color_sub_.unsubscribe();  // all inputs or none
      throw;
    }
    info_sub_.subscribe(nh, "depth/camera_info", queue);
    if (poses_) {
      // The D435i's accelerometer at a few hundred Hz: a deep queue, cheap callbacks.
      const boost::function<void(const sensor_msgs::ImuConstPtr&)> imu_callback =
          [this](const sensor_msgs::ImuConstPtr& imu) {
            guarded("imu callback", [&] { poses_->imuCallback(imu); });
          };
      imu_sub_ = nh.subscribe<sensor_msgs::Imu>("imu", 200, imu_callback, alive_);
    }
  } else {
    info_sub_.subscribe(nh, "rgb/camera_info", queue);
  }
  subscribed_ = true;
  NODELET_DEBUG("subscribed to %s, %s", color_topic_.c_str(), info_topic_.c_str());
}

void StairNetNodelet::compressedInputError(const std::string& topic_and_reason) {
  const std::string text = "compressed input rejected: " + topic_and_reason;
  statistics_.problem(stairnet::NodeStatistics::Problem::kInput, text);
  NODELET_ERROR_THROTTLE(2.0, "%s", text.c_str());
}

void StairNetNodelet::unsubscribeInputs() {
  color_sub_.unsubscribe();
  depth_sub_.unsubscribe();
  info_sub_.unsubscribe();
  imu_sub_.shutdown();
  subscribed_ = false;
  slot_.clear();
  NODELET_DEBUG("no subscribers: unsubscribed from the inputs");
}

void StairNetNodelet::reject(const std::string& reason) {
  statistics_.frameRejected(reason);
  NODELET_ERROR_THROTTLE(2.0, "frame rejected: %s", reason.c_str());
}

void StairNetNodelet::rgbdCallback(const sensor_msgs::ImageConstPtr& color,
                                   const sensor_msgs::ImageConstPtr& depth,
                                   const sensor_msgs::CameraInfoConstPtr& info) {
  guarded("rgbd callback", [&] {
    ++synced_frames_;
    statistics_.frameReceived();
    std::optional<std::string> problem = checkColorImage(*color, color_topic_);
    if (!problem) problem = checkDepthImage(*depth, depth_topic_);
    if (!problem) problem = checkAlignment(*color, color_topic_, *depth, depth_topic_);
    InputFrame frame;
    if (!problem) {
      problem = intrinsicsFor(*info, info_topic_, *depth, depth_topic_, frame.depth_intrinsics);
    }
    if (problem) {
      reject(*problem);
      return;
    }
    frame.order = *colorOrderOf(color->encoding);
    // Shares the message buffers: the callback copies nothing.
    frame.color = cv_bridge::toCvShare(color);
    frame.depth = cv_bridge::toCvShare(depth);
    frame.header = color->header;
    enqueue(std::move(frame));
  });
}

void StairNetNodelet::rgbCallback(const sensor_msgs::ImageConstPtr& color,
                                  const sensor_msgs::CameraInfoConstPtr& info) {
  guarded("rgb callback", [&] {
    ++synced_frames_;
    statistics_.frameReceived();
    InputFrame frame;
    std::optional<std::string> problem = checkColorImage(*color, color_topic_);
    if (!problem) {
      // Only validated here: image-space results need no intrinsics.
      stairnet::PinholeIntrinsics color_intrinsics;
      problem = intrinsicsFor(*info, info_topic_, *color, color_topic_, color_intrinsics);
    }
    if (problem) {
      reject(*problem);
      return;
    }
    frame.order = *colorOrderOf(color->encoding);
    frame.color = cv_bridge::toCvShare(color);
    frame.header = color->header;
    enqueue(std::move(frame));
  });
}

void StairNetNodelet::enqueue(InputFrame frame) {
  if (slot_.put(std::move(frame))) {
    statistics_.frameDropped();
  }
}

void StairNetNodelet::loadModel() {
  stairnet::ModelOptions model;
  model.path = params_.model_path;
  model.device = params_.device;
  model.allow_fallback_to_cpu = params_.allow_device_fallback;
  model.warn = [this](const std::string& warning) {
    NODELET_WARN("%s", warning.c_str());
    std::lock_guard<std::mutex> lock(model_mutex_);
    device_warning_ = warning;
  };
  {
    std::lock_guard<std::mutex> lock(params_mutex_);
    perception_params_.post = pending_post_;
    publish_color_ = pending_publish_color_;
    params_changed_ = false;
  }
  std::string failure;
  if (!std::ifstream(params_.model_path).good()) {
    failure = "model file '" + params_.model_path +
              "' does not exist or is not readable (set ~model_path)";
  } else {
    try {
      perception_ = std::make_unique<stairnet::StairPerception>(model, perception_params_);
    } catch (const std::exception& error) {
      failure = "cannot load model '" + params_.model_path + "': " + error.what();
    }
  }
  {
    std::lock_guard<std::mutex> lock(model_mutex_);
    if (failure.empty()) {
      model_state_ = ModelState::kLoaded;
      model_info_ = perception_->pipeline()->modelInfo();
      model_status_ = "loaded";
    } else {
      model_state_ = ModelState::kFailed;
      model_status_ = failure;
    }
  }
  if (failure.empty()) {
    const stairnet::ModelInfo& info = model_info_;
    NODELET_INFO("model %s loaded on %s: input %dx%d, grid %dx%d", info.path.c_str(),
                 stairnet::computeDeviceName(info.device), info.input_size, info.input_size,
                 info.grid_rows, info.grid_cols);
  } else {
    // Stay up without processing: diagnostics say why, and the manager keeps running.
    NODELET_ERROR("%s; the node stays up but processes nothing", failure.c_str());
  }
}

void StairNetNodelet::workerLoop() {
  guarded("model loading", [this] { loadModel(); });
  if (!perception_) {
    return;
  }
  connectCb();  // outputs may have gained subscribers while the model loaded
  InputFrame frame;
  while (slot_.take(frame)) {
    guarded("processing", [&] { processFrame(frame); });
    frame = InputFrame();  // release the message buffers before waiting
  }
}

}  // namespace stairnet_ros

PLUGINLIB_EXPORT_CLASS(stairnet_ros::StairNetNodelet, nodelet::Nodelet)
