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
#include "stairnet_ros/step_label_markers.hpp"

namespace stairnet_ros {
namespace {

std::string defaultModelPath() {
  const std::string package = ros::package::getPath("stairnet_ros");
  return (package.empty() ? std::string(".") : package) + "/models/stairnet_v3_demo.onnx";
}

std::string stampText(const ros::Time& stamp) {
  return std::to_string(stamp.sec) + "." + std::to_string(stamp.nsec);
}

}  // namespace

template <typename Body>
void StairNetNodelet::guarded(const char* where, Body&& body) {
  try {
    body();
  } catch (const std::exception& error) {
    const std::string text = std::string(where) + ": " + error.what();
    statistics_.problem(stairnet::NodeStatistics::Problem::kProcessing, text);
    NODELET_ERROR_THROTTLE(2.0, "%s", text.c_str());
  } catch (...) {
    const std::string text = std::string(where) + ": unknown exception";
    statistics_.problem(stairnet::NodeStatistics::Problem::kProcessing, text);
    NODELET_ERROR_THROTTLE(2.0, "%s", text.c_str());
  }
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
  const StairGeometryParams geometry_params = readStairGeometryParams(private_nh);
  if (geometry_params.enabled && params_.use_depth) {
    tf_buffer_ = std::make_shared<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    geometry_ = std::make_unique<StairGeometryStage>(geometry_params, tf_buffer_);
    updater_->add("stair geometry", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
      geometry_->diagnose(status);
    });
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

void StairNetNodelet::readStartupParams() {
  ParameterReader reader(getPrivateNodeHandle());
  params_.model_path = defaultModelPath();
  reader.read("model_path", params_.model_path);
  if (params_.model_path.empty()) {
    params_.model_path = defaultModelPath();
  }
  reader.read("device", params_.device);
  reader.read("allow_device_fallback", params_.allow_device_fallback);
  reader.read("enable_depth", "use_depth", params_.use_depth);
  reader.read("exact_sync", params_.exact_sync);
  reader.read("queue_size", params_.queue_size);
  if (params_.queue_size < 1) {
    NODELET_WARN("~queue_size %d is below 1; using 1", params_.queue_size);
    params_.queue_size = 1;
  }
  reader.read("image_transport", params_.image_transport);
  reader.read("depth_image_transport", params_.depth_image_transport);
  reader.read("min_surface_fraction", params_.stair_model.min_surface_fraction);
  reader.read("endpoint_fraction", params_.stair_model.endpoint_fraction);
  reader.read("marker_line_width", params_.markers.line_width);
  reader.read("marker_max_depth_jump", params_.markers.max_depth_jump);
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
  if (geometry_) {
    footholds_pub_ = private_nh.advertise<visualization_msgs::MarkerArray>("footholds", 5, connect,
                                                                           connect, alive_);
    step_labels_pub_ = private_nh.advertise<visualization_msgs::MarkerArray>(
        "step_labels", 5, connect, connect, alive_);
  }
  if (geometry_ && geometry_->params().track) {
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
    if (geometry_) {
      // The D435i's accelerometer at a few hundred Hz: a deep queue, cheap callbacks.
      const boost::function<void(const sensor_msgs::ImuConstPtr&)> imu_callback =
          [this](const sensor_msgs::ImuConstPtr& imu) {
            guarded("imu callback", [&] { geometry_->imuCallback(imu); });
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

void StairNetNodelet::reconfigure(StairNetConfig& config, uint32_t /*level*/) {
  guarded("reconfigure", [&] {
    const std::optional<std::string> empty_range =
        emptyLimitRange({{"min_depth", "max_depth", config.min_depth, config.max_depth},
                         {"min_rise", "max_rise", config.min_rise, config.max_rise},
                         {"min_run", "max_run", config.min_run, config.max_run}});
    if (empty_range) {
      // The server publishes what the callback leaves in `config`: the old values.
      config = accepted_config_ ? *accepted_config_ : StairNetConfig::__getDefault__();
      NODELET_WARN("dynamic_reconfigure: %s: change rejected, keeping %s", empty_range->c_str(),
                   accepted_config_ ? "the previous values" : "the defaults");
    }
    accepted_config_ = config;
    stairnet::PostProcessParams post;
    post.linker.confidence_threshold = static_cast<float>(config.linker_confidence);
    post.linker.max_cells = config.max_cells;
    post.linker.min_group_cells = config.min_group_cells;
    post.linker.endpoint_merge_distance = static_cast<float>(config.endpoint_merge_distance);
    post.linker.line_merge_distance = static_cast<float>(config.line_merge_distance);
    post.cell_confidence = static_cast<float>(config.cell_confidence);
    post.cloud.min_depth = config.min_depth;
    post.cloud.max_depth = config.max_depth;
    post.cloud.stride = config.cloud_stride;
    post.cloud.with_color = config.publish_color;
    post.compute_class_mask = true;
    stairnet::SurfaceSource surface_source = stairnet::SurfaceSource::kNetwork;
    if (!stairnet::parseSurfaceSource(config.surface_source, surface_source)) {
      NODELET_WARN("surface_source '%s' is not fused, network or depth: using network",
                   config.surface_source.c_str());
      config.surface_source = stairnet::surfaceSourceName(surface_source);
    }
    std::lock_guard<std::mutex> lock(params_mutex_);
    reconfigureFootholds(config);
    pending_surface_source_ = surface_source;
    pending_post_ = post;
    pending_publish_color_ = config.publish_color;
    pending_config_ = config;
    params_changed_ = true;
  });
}

// Called with params_mutex_ held.
void StairNetNodelet::reconfigureFootholds(StairNetConfig& config) {
  stairnet::FootholdParams footholds;
  footholds.front_margin = config.foothold_front_margin;
  footholds.back_margin = config.foothold_back_margin;
  footholds.side_margin = config.foothold_side_margin;
  footholds.sigma_k = config.foothold_sigma_k;
  footholds.min_depth = config.min_foothold_depth;
  const std::string problem = footholdParamsProblem(footholds);
  if (!problem.empty()) {
    NODELET_ERROR("dynamic_reconfigure: %s; keeping the previous foothold parameters",
                  problem.c_str());
    // The server then reports the values in use.
    config.foothold_front_margin = accepted_footholds_.front_margin;
    config.foothold_back_margin = accepted_footholds_.back_margin;
    config.foothold_side_margin = accepted_footholds_.side_margin;
    config.foothold_sigma_k = accepted_footholds_.sigma_k;
    config.min_foothold_depth = accepted_footholds_.min_depth;
    return;
  }
  accepted_footholds_ = footholds;
  footholds_changed_ = true;
}

void StairNetNodelet::applyPendingParams() {
  const bool want_depth_estimate = depth_estimate_pub_.getNumSubscribers() > 0;
  std::lock_guard<std::mutex> lock(params_mutex_);
  if (footholds_changed_ && geometry_) {
    geometry_->setFootholdParams(accepted_footholds_);
    footholds_changed_ = false;
  }
  if (!params_changed_ && want_depth_estimate == depth_estimate_enabled_) {
    return;
  }
  stairnet::PostProcessParams post = pending_post_;
  // The depth head is mapped back to the image only while someone looks at it.
  post.compute_depth_estimate = want_depth_estimate;
  pipeline_->postProcessor().setParams(post);
  if (geometry_) {
    geometry_->setStepLimits(pending_config_.min_rise, pending_config_.max_rise,
                             pending_config_.min_run, pending_config_.max_run);
  }
  publish_color_ = pending_publish_color_;
  if (geometry_) geometry_->setSurfaceSource(pending_surface_source_);
  depth_estimate_enabled_ = want_depth_estimate;
  params_changed_ = false;
}

void StairNetNodelet::loadModel() {
  stairnet::PipelineConfig config;
  config.model.path = params_.model_path;
  config.model.device = params_.device;
  config.model.allow_fallback_to_cpu = params_.allow_device_fallback;
  config.model.warn = [this](const std::string& warning) {
    NODELET_WARN("%s", warning.c_str());
    std::lock_guard<std::mutex> lock(model_mutex_);
    device_warning_ = warning;
  };
  {
    std::lock_guard<std::mutex> lock(params_mutex_);
    config.post = pending_post_;
    publish_color_ = pending_publish_color_;
    params_changed_ = false;
  }
  std::string failure;
  if (!std::ifstream(params_.model_path).good()) {
    failure = "model file '" + params_.model_path +
              "' does not exist or is not readable (set ~model_path)";
  } else {
    try {
      pipeline_ = std::make_unique<stairnet::Pipeline>(config);
    } catch (const std::exception& error) {
      failure = "cannot load model '" + params_.model_path + "': " + error.what();
    }
  }
  {
    std::lock_guard<std::mutex> lock(model_mutex_);
    if (failure.empty()) {
      model_state_ = ModelState::kLoaded;
      model_info_ = pipeline_->modelInfo();
      model_status_ = "loaded";
    } else {
      model_state_ = ModelState::kFailed;
      model_status_ = failure;
    }
  }
  if (failure.empty()) {
    const stairnet::ModelInfo& info = pipeline_->modelInfo();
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
  if (!pipeline_) {
    return;
  }
  connectCb();  // outputs may have gained subscribers while the model loaded
  InputFrame frame;
  while (slot_.take(frame)) {
    guarded("processing", [&] { processFrame(frame); });
    frame = InputFrame();  // release the message buffers before waiting
  }
}

void StairNetNodelet::processFrame(const InputFrame& frame) {
  stairnet::Stopwatch node_clock;
  stairnet::ProcessCpuStopwatch node_cpu;
  applyPendingParams();
  const stairnet::PostProcessParams& post = pipeline_->postProcessor().params();

  stairnet::FrameInput input;
  input.image = frame.color->image;
  input.order = frame.order;
  const bool with_depth = static_cast<bool>(frame.depth);
  if (with_depth) {
    input.depth = frame.depth->image;
    input.depth_intrinsics = frame.depth_intrinsics;
    depth_lookup_.reset(input.depth, input.depth_intrinsics, input.image.size(),
                        post.cloud.min_depth, post.cloud.max_depth);
    if (!depth_lookup_.hasValid(4)) {
      const std::string text =
          depth_topic_ + ": no valid depth in [" + std::to_string(post.cloud.min_depth) + ", " +
          std::to_string(post.cloud.max_depth) + "] m (frame " + stampText(frame.header.stamp) +
          "): riser/tread clouds are empty, lines have no 3D endpoints";
      statistics_.problem(stairnet::NodeStatistics::Problem::kDepth, text);
      NODELET_WARN_THROTTLE(2.0, "%s", text.c_str());
    }
  } else {
    depth_lookup_ = stairnet::DepthLookup();
  }

  pipeline_->process(input, detection_);

  std_msgs::Header header = frame.header;
  if (with_depth) {
    header.frame_id = frame.depth->header.frame_id;  // equal to the colour frame (checked)
  }

  // Messages are built for subscribed outputs only; each is a fresh buffer because intra-process
  // subscribers keep the published pointer (the clouds reuse theirs once nobody holds them).
  boost::shared_ptr<visualization_msgs::MarkerArray> markers;
  if (with_depth && markers_pub_.getNumSubscribers() > 0) {
    markers = boost::make_shared<visualization_msgs::MarkerArray>();
    buildLineMarkers(detection_.lines, depth_lookup_, header, params_.markers, *markers);
  }
  sensor_msgs::ImagePtr debug_image;
  if (debug_pub_.getNumSubscribers() > 0) {
    debug_image = boost::make_shared<sensor_msgs::Image>();
    debug_image->header = frame.header;
    debug_image->width = input.image.cols;
    debug_image->height = input.image.rows;
    debug_image->encoding = sensor_msgs::image_encodings::RGB8;
    debug_image->step = debug_image->width * 3;
    debug_image->data.resize(static_cast<std::size_t>(debug_image->step) * debug_image->height);
    cv::Mat canvas(input.image.rows, input.image.cols, CV_8UC3, debug_image->data.data(),
                   debug_image->step);
    overlay_.draw(input.image, input.order, detection_.class_mask, detection_.lines, canvas);
  }
  sensor_msgs::ImagePtr depth_estimate;
  if (depth_estimate_pub_.getNumSubscribers() > 0 && !detection_.depth_estimate.empty()) {
    depth_estimate = cv_bridge::CvImage(frame.header, sensor_msgs::image_encodings::TYPE_32FC1,
                                        detection_.depth_estimate)
                         .toImageMsg();
  }

  auto model = boost::make_shared<StairModel>();
  StairModelTimings timings;
  timings.inference_ms = detection_.timings.inference_ms;
  double node_ms = node_clock.lap();
  timings.postprocess_ms = std::max(0.0, node_ms - detection_.timings.inference_ms);
  fillStairModel(detection_, depth_lookup_, header, timings, params_.stair_model, *model);

  // The 3D stair model: geometry into `model` (which moves into ~target_frame when tf allows),
  // its markers into `markers`, the tracked stair into `tracked`. It runs on every frame, also
  // without subscribers to its outputs, so that the tracker sees every detection.
  boost::shared_ptr<StairModel> tracked;
  boost::shared_ptr<visualization_msgs::MarkerArray> footholds;
  if (with_depth && geometry_) {
    tracked = boost::make_shared<StairModel>();
    if (!geometry_->process(detection_, frame.depth_intrinsics, input.image.size(), header, *model,
                            markers.get(), tracked.get(), &input.depth)) {
      tracked.reset();
    }
    // The published clouds: the points on the stair's surfaces when there is a stair.
    if (geometry_->filterClouds(detection_.clouds)) {
      model->riser_point_count = static_cast<std::uint32_t>(detection_.clouds.riser.size());
      model->tread_point_count = static_cast<std::uint32_t>(detection_.clouds.tread.size());
    }
    if (debug_image) {
      // The 3D result in the image's corner, so that a viewer of ~debug_image sees it too.
      cv::Mat canvas(input.image.rows, input.image.cols, CV_8UC3, debug_image->data.data(),
                     debug_image->step);
      stairnet::DebugOverlay::drawCornerText(
          stairnet::DebugOverlay::geometryText(model->step_count, model->mean_rise,
                                               model->mean_run),
          canvas);
    }
    if (footholds_pub_.getNumSubscribers() > 0) {
      footholds = boost::make_shared<visualization_msgs::MarkerArray>();
      geometry_->appendFootholdMarkers(*footholds);
    }
    const double geometry_ms = node_clock.lap();
    node_ms += geometry_ms;
    model->postprocess_ms += static_cast<float>(geometry_ms);
  }
  boost::shared_ptr<sensor_msgs::PointCloud2> riser_cloud, tread_cloud;
  if (with_depth && riser_pub_.getNumSubscribers() > 0) {
    riser_cloud = reusableMessage(riser_message_);
    toPointCloud2(detection_.clouds.riser, publish_color_, header, *riser_cloud);
  }
  if (with_depth && tread_pub_.getNumSubscribers() > 0) {
    tread_cloud = reusableMessage(tread_message_);
    toPointCloud2(detection_.clouds.tread, publish_color_, header, *tread_cloud);
  }
  const double cloud_ms = node_clock.lap();
  node_ms += cloud_ms;
  model->postprocess_ms += static_cast<float>(cloud_ms);
  model->overhead_cpu_ms =
      static_cast<float>(std::max(0.0, node_cpu.lap() - detection_.timings.inference_cpu_ms));

  model->latency_ms = static_cast<float>((ros::Time::now() - frame.header.stamp).toSec() * 1e3);
  if (tracked) {
    tracked->inference_ms = model->inference_ms;
    tracked->postprocess_ms = model->postprocess_ms;
    tracked->latency_ms = model->latency_ms;
    tracked->overhead_cpu_ms = model->overhead_cpu_ms;
  }

  if (model_pub_.getNumSubscribers() > 0) model_pub_.publish(model);
  if (tracked && tracked_pub_.getNumSubscribers() > 0) tracked_pub_.publish(tracked);
  if (markers) markers_pub_.publish(markers);
  if (footholds) footholds_pub_.publish(footholds);
  if (with_depth && geometry_) publishStepLabels(step_labels_pub_, *model, tracked.get());
  if (riser_cloud) riser_pub_.publish(riser_cloud);
  if (tread_cloud) tread_pub_.publish(tread_cloud);
  if (debug_image) debug_pub_.publish(debug_image);
  if (depth_estimate) depth_estimate_pub_.publish(depth_estimate);

  statistics_.frameProcessed(model->latency_ms, node_ms + node_clock.lap(), model->detected);
}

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

PLUGINLIB_EXPORT_CLASS(stairnet_ros::StairNetNodelet, nodelet::Nodelet)
