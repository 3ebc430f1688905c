#include "stairnet_ros/stair_model_parameters.hpp"

#include <sstream>

#include <ros/console.h>

#include "stairnet_ros/parameter_reader.hpp"

namespace stairnet_ros {
namespace {

// The ROS parameter of each FootholdParams field.
std::string footholdParamName(const std::string& field) {
  if (field == "min_depth") return "~min_foothold_depth";
  return "~foothold_" + field;
}

}  // namespace

std::string footholdParamsProblem(const stairnet::FootholdParams& params) {
  double value = 0.0;
  const char* field = stairnet::invalidFootholdParam(params, &value);
  if (!field) return {};
  std::ostringstream text;
  text << footholdParamName(field) << " must be a finite value >= 0 (got " << value << ")";
  return text.str();
}

void readStairModelParams(const ros::NodeHandle& nh, stairnet::StairPerceptionParams& p,
                          StairFrameParams& frames) {
  ParameterReader reader(nh);
  reader.read("enable_stair_model", "stair_geometry", p.stair_model);
  reader.read("target_frame", frames.target_frame);
  reader.read("fixed_frame", frames.fixed_frame);
  reader.read("gravity_frame", frames.gravity_frame);
  reader.read("tf_timeout", frames.tf_timeout);
  reader.read("imu_time_constant", frames.imu_time_constant);
  reader.read("imu_max_age", frames.imu_max_age);
  reader.read("enable_tracking", "track_stairs", p.track);
  reader.read("enable_cloud_filter", "filter_clouds", p.filter_clouds);
  reader.read("min_rise", p.model.min_rise);
  reader.read("max_rise", p.model.max_rise);
  reader.read("min_run", p.model.min_run);
  reader.read("max_run", p.model.max_run);
  reader.read("max_tread_tilt_deg", p.model.max_tread_tilt_deg);
  reader.read("max_riser_tilt_deg", p.model.max_riser_tilt_deg);
  reader.read("min_surface_pixels", p.model.min_surface_pixels);
  reader.read("enable_depth_relabel", "relabel_by_depth", p.model.relabel_by_depth);
  reader.read("enable_flight_extension", "extend_flight", p.model.extend_flight);
  std::string surface_source = stairnet::surfaceSourceName(p.model.surface_source);
  reader.read("surface_source", surface_source);
  if (!stairnet::parseSurfaceSource(surface_source, p.model.surface_source)) {
    ROS_WARN("stair geometry: ~surface_source '%s' is not fused, network or depth; using %s",
             surface_source.c_str(), stairnet::surfaceSourceName(p.model.surface_source));
  }
  reader.read("track_timeout", p.tracker.timeout_s);
  reader.read("track_min_hits", p.tracker.min_hits);
  stairnet::FootholdParams footholds;
  reader.read("foothold_front_margin", footholds.front_margin);
  reader.read("foothold_back_margin", footholds.back_margin);
  reader.read("foothold_side_margin", footholds.side_margin);
  reader.read("foothold_sigma_k", footholds.sigma_k);
  reader.read("min_foothold_depth", footholds.min_depth);
  const std::string foothold_problem = footholdParamsProblem(footholds);
  if (foothold_problem.empty()) {
    p.footholds = footholds;
  } else {
    ROS_ERROR("stair geometry: %s; using the default foothold parameters",
              foothold_problem.c_str());
    // The parameter server reports the values in force.
    nh.setParam("foothold_front_margin", p.footholds.front_margin);
    nh.setParam("foothold_back_margin", p.footholds.back_margin);
    nh.setParam("foothold_side_margin", p.footholds.side_margin);
    nh.setParam("foothold_sigma_k", p.footholds.sigma_k);
    nh.setParam("min_foothold_depth", p.footholds.min_depth);
  }
  if (!(p.model.min_rise > 0.0 && p.model.min_rise < p.model.max_rise && p.model.min_run > 0.0 &&
        p.model.min_run < p.model.max_run)) {
    ROS_WARN(
        "stair geometry: rise/run limits [%g, %g] / [%g, %g] m are not valid ranges; "
        "using the defaults",
        p.model.min_rise, p.model.max_rise, p.model.min_run, p.model.max_run);
    const stairnet::StairModelParams defaults;
    p.model.min_rise = defaults.min_rise;
    p.model.max_rise = defaults.max_rise;
    p.model.min_run = defaults.min_run;
    p.model.max_run = defaults.max_run;
  }
}

}  // namespace stairnet_ros
