// StairNetNodelet's parameters: those read once at start-up, and dynamic_reconfigure's, which
// the inference thread applies before its next frame.
#include <optional>
#include <string>

#include <ros/package.h>

#include "stairnet_ros/limit_pairs.hpp"
#include "stairnet_ros/parameter_reader.hpp"
#include "stairnet_ros/stair_model_parameters.hpp"
#include "stairnet_ros/stair_net_nodelet.hpp"

namespace stairnet_ros {
namespace {

std::string defaultModelPath() {
  const std::string package = ros::package::getPath("stairnet_ros");
  return (package.empty() ? std::string(".") : package) + "/models/stairnet_v3_demo.onnx";
}

}  // namespace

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
  reader.read("min_surface_fraction", perception_params_.min_surface_fraction);
  reader.read("endpoint_fraction", perception_params_.endpoint_fraction);
  reader.read("marker_line_width", params_.markers.line_width);
  reader.read("marker_max_depth_jump", params_.markers.max_depth_jump);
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
  if (footholds_changed_) {
    perception_->setFootholdParams(accepted_footholds_);
    footholds_changed_ = false;
  }
  if (!params_changed_ && want_depth_estimate == depth_estimate_enabled_) {
    return;
  }
  stairnet::PostProcessParams post = pending_post_;
  // The depth head is mapped back to the image only while someone looks at it.
  post.compute_depth_estimate = want_depth_estimate;
  perception_->setPostProcessParams(post);
  perception_->setStepLimits(pending_config_.min_rise, pending_config_.max_rise,
                             pending_config_.min_run, pending_config_.max_run);
  publish_color_ = pending_publish_color_;
  perception_->setSurfaceSource(pending_surface_source_);
  depth_estimate_enabled_ = want_depth_estimate;
  params_changed_ = false;
}

}  // namespace stairnet_ros
