// StairNetNodelet's inference thread, one frame: convert the input, StairPerception::process,
// convert the FrameResult into the messages (each built once), publish.
#include <algorithm>
#include <limits>
#include <string>

#include <sensor_msgs/image_encodings.h>

#include "stairnet/cpu_stopwatch.hpp"
#include "stairnet/stopwatch.hpp"
#include "stairnet_ros/cloud_message.hpp"
#include "stairnet_ros/foothold_markers.hpp"
#include "stairnet_ros/geometry_markers.hpp"
#include "stairnet_ros/stair_model_message.hpp"
#include "stairnet_ros/stair_net_nodelet.hpp"
#include "stairnet_ros/step_label_markers.hpp"

namespace stairnet_ros {
namespace {

std::string stampText(const ros::Time& stamp) {
  return std::to_string(stamp.sec) + "." + std::to_string(stamp.nsec);
}

std_msgs::Header inFrame(std_msgs::Header header, const std::string& frame_id) {
  header.frame_id = frame_id;
  return header;
}

}  // namespace

// Messages are built for subscribed outputs only; each is a fresh buffer because intra-process
// subscribers keep the published pointer (the clouds reuse theirs once nobody holds them).
struct StairNetNodelet::FrameMessages {
  boost::shared_ptr<StairModel> model, tracked;
  boost::shared_ptr<visualization_msgs::MarkerArray> markers, footholds;
  boost::shared_ptr<sensor_msgs::PointCloud2> riser_cloud, tread_cloud;
  sensor_msgs::ImagePtr debug_image, depth_estimate;
  bool step_labels = false;  // the 3D stair model ran: ~step_labels from the stair models
};

void StairNetNodelet::processFrame(const InputFrame& frame) {
  stairnet::Stopwatch node_clock;
  stairnet::ProcessCpuStopwatch node_cpu;
  applyPendingParams();

  stairnet::FrameInput input;
  input.image = frame.color->image;
  input.order = frame.order;
  std_msgs::Header camera_header = frame.header;
  if (frame.depth) {
    input.depth = frame.depth->image;
    input.depth_intrinsics = frame.depth_intrinsics;
    camera_header.frame_id = frame.depth->header.frame_id;  // equal to the colour frame (checked)
  }
  // The 3D stair model's pose (tf, else the IMU, else the camera frame without gravity).
  FrameGeometry geometry;
  geometry.frame_id = camera_header.frame_id;
  geometry.pose.time = camera_header.stamp.toSec();
  if (poses_ && frame.depth) geometry = poses_->lookup(camera_header);

  const stairnet::FrameResult& result = perception_->process(input, geometry.pose);
  if (frame.depth && !result.depth_valid) warnNoValidDepth(frame);
  if (stair_status_ && result.has_stair_model) {
    stair_status_->record(camera_header, geometry, result, *perception_);
  }

  FrameMessages messages;
  messages.step_labels = result.has_stair_model;
  buildMarkers(camera_header, geometry, result, messages);
  buildImages(frame, result, messages);
  if (frame.depth) buildClouds(camera_header, result, messages);

  // The stair models last, so that their timings cover everything else.
  const stairnet::StageTimings& network = result.timings.network;
  StairModelTimings timings;
  timings.inference_ms = network.inference_ms;
  const double node_ms = node_clock.lap();
  timings.postprocess_ms = std::max(0.0, node_ms - network.inference_ms);
  timings.overhead_cpu_ms = std::max(0.0, node_cpu.lap() - network.inference_cpu_ms);
  timings.latency_ms = (ros::Time::now() - frame.header.stamp).toSec() * 1e3;
  messages.model = boost::make_shared<StairModel>();
  fillStairModel(result, inFrame(camera_header, geometry.frame_id), timings, *messages.model);
  if (result.tracking == stairnet::TrackingState::kTracked) {
    messages.tracked = boost::make_shared<StairModel>();
    fillTrackedStairModel(result, inFrame(camera_header, poses_->params().fixed_frame), timings,
                          *messages.tracked);
  }
  publish(messages);
  statistics_.frameProcessed(messages.model->latency_ms, node_ms + node_clock.lap(),
                             result.detected);
}

void StairNetNodelet::warnNoValidDepth(const InputFrame& frame) {
  const stairnet::CloudParams& cloud = perception_->params().post.cloud;
  const std::string text =
      depth_topic_ + ": no valid depth in [" + std::to_string(cloud.min_depth) + ", " +
      std::to_string(cloud.max_depth) + "] m (frame " + stampText(frame.header.stamp) +
      "): riser/tread clouds are empty, lines have no 3D endpoints";
  statistics_.problem(stairnet::NodeStatistics::Problem::kDepth, text);
  NODELET_WARN_THROTTLE(2.0, "%s", text.c_str());
}

void StairNetNodelet::buildClouds(const std_msgs::Header& camera_header,
                                  const stairnet::FrameResult& result, FrameMessages& messages) {
  if (riser_pub_.getNumSubscribers() > 0) {
    messages.riser_cloud = reusableMessage(riser_message_);
    toPointCloud2(result.clouds().riser, publish_color_, camera_header, *messages.riser_cloud);
  }
  if (tread_pub_.getNumSubscribers() > 0) {
    messages.tread_cloud = reusableMessage(tread_message_);
    toPointCloud2(result.clouds().tread, publish_color_, camera_header, *messages.tread_cloud);
  }
}

void StairNetNodelet::buildMarkers(const std_msgs::Header& camera_header,
                                   const FrameGeometry& geometry,
                                   const stairnet::FrameResult& result, FrameMessages& messages) {
  const bool tracked = result.tracking == stairnet::TrackingState::kTracked;
  const std_msgs::Header stair_header = inFrame(camera_header, geometry.frame_id);
  const std_msgs::Header fixed_header =
      poses_ ? inFrame(camera_header, poses_->params().fixed_frame) : camera_header;
  if (tracked) tracked_foothold_header_ = fixed_header;
  if (!result.depth.empty() && markers_pub_.getNumSubscribers() > 0) {
    messages.markers = boost::make_shared<visualization_msgs::MarkerArray>();
    visualization_msgs::MarkerArray& markers = *messages.markers;
    // The lines follow the depth in the camera frame; the stairs are in their own frames.
    buildLineMarkers(result.detection.lines, result.depth, camera_header, params_.markers, markers);
    if (result.has_stair_model) {
      appendGeometryMarkers(result.stair, stair_header, 0, false, markers);
      if (tracked) appendGeometryMarkers(result.tracked_stair, fixed_header, 10, true, markers);
    }
  }
  if (result.has_stair_model && footholds_pub_.getNumSubscribers() > 0) {
    messages.footholds = boost::make_shared<visualization_msgs::MarkerArray>();
    appendFootholdMarkers(result.footholds, stair_header, "footholds", *messages.footholds);
    // Once there was a tracked stair, its footholds are deleted where they were drawn.
    if (!tracked_foothold_header_.frame_id.empty()) {
      appendFootholdMarkers(result.tracked_footholds, tracked_foothold_header_, "tracked_footholds",
                            *messages.footholds);
    }
  }
}

void StairNetNodelet::buildImages(const InputFrame& frame, const stairnet::FrameResult& result,
                                  FrameMessages& messages) {
  const cv::Mat& image = frame.color->image;
  if (debug_pub_.getNumSubscribers() > 0) {
    auto debug_image = boost::make_shared<sensor_msgs::Image>();
    debug_image->header = frame.header;
    debug_image->width = image.cols;
    debug_image->height = image.rows;
    debug_image->encoding = sensor_msgs::image_encodings::RGB8;
    debug_image->step = debug_image->width * 3;
    debug_image->data.resize(static_cast<std::size_t>(debug_image->step) * debug_image->height);
    cv::Mat canvas(image.rows, image.cols, CV_8UC3, debug_image->data.data(), debug_image->step);
    const stairnet::Detection& detection = result.detection;
    overlay_.draw(image, frame.order, detection.class_mask, detection.lines, canvas);
    if (result.has_stair_model) {
      // The 3D result in the image's corner, so that a viewer of ~debug_image sees it too
      // (rounded as ~stair_model carries it).
      const stairnet::StairEstimate& stair = result.stair;
      const float nan = std::numeric_limits<float>::quiet_NaN();
      stairnet::DebugOverlay::drawCornerText(
          stairnet::DebugOverlay::geometryText(
              static_cast<unsigned>(stair.step_count),
              stair.detected ? static_cast<float>(stair.mean_rise) : nan,
              stair.detected ? static_cast<float>(stair.mean_run) : nan),
          canvas);
    }
    messages.debug_image = debug_image;
  }
  if (depth_estimate_pub_.getNumSubscribers() > 0 && !result.detection.depth_estimate.empty()) {
    messages.depth_estimate =
        cv_bridge::CvImage(frame.header, sensor_msgs::image_encodings::TYPE_32FC1,
                           result.detection.depth_estimate)
            .toImageMsg();
  }
}

void StairNetNodelet::publish(const FrameMessages& messages) {
  if (model_pub_.getNumSubscribers() > 0) model_pub_.publish(messages.model);
  if (messages.tracked && tracked_pub_.getNumSubscribers() > 0) {
    tracked_pub_.publish(messages.tracked);
  }
  if (messages.markers) markers_pub_.publish(messages.markers);
  if (messages.footholds) footholds_pub_.publish(messages.footholds);
  if (messages.step_labels) {
    publishStepLabels(step_labels_pub_, *messages.model, messages.tracked.get());
  }
  if (messages.riser_cloud) riser_pub_.publish(messages.riser_cloud);
  if (messages.tread_cloud) tread_pub_.publish(messages.tread_cloud);
  if (messages.debug_image) debug_pub_.publish(messages.debug_image);
  if (messages.depth_estimate) depth_estimate_pub_.publish(messages.depth_estimate);
}

}  // namespace stairnet_ros
