#include "stairnet_ros/stair_geometry_stage.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>
#include <utility>

#include <tf2_eigen/tf2_eigen.h>

#include "stairnet/stopwatch.hpp"
#include "stairnet_ros/foothold_markers.hpp"
#include "stairnet_ros/message_conversions.hpp"
#include "stairnet_ros/parameter_reader.hpp"
#include "stairnet_ros/stair_model_message.hpp"

namespace stairnet_ros {
namespace {

float toFloat(double v) { return static_cast<float>(v); }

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

void moveLinePoint(geometry_msgs::Point& point, const Eigen::Isometry3d& target_from_camera) {
  const Eigen::Vector3d p(point.x, point.y, point.z);
  if (!p.allFinite()) return;
  point = toPoint(target_from_camera * p);
}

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

StairGeometryParams readStairGeometryParams(const ros::NodeHandle& nh) {
  StairGeometryParams p;
  ParameterReader reader(nh);
  reader.read("enable_stair_model", "stair_geometry", p.enabled);
  reader.read("target_frame", p.target_frame);
  reader.read("fixed_frame", p.fixed_frame);
  reader.read("gravity_frame", p.gravity_frame);
  reader.read("tf_timeout", p.tf_timeout);
  reader.read("imu_time_constant", p.imu_time_constant);
  reader.read("imu_max_age", p.imu_max_age);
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
  return p;
}

StairGeometryStage::StairGeometryStage(StairGeometryParams params,
                                       std::shared_ptr<tf2_ros::Buffer> tf)
    : params_(std::move(params)),
      tf_(std::move(tf)),
      fusion_(params_.model),
      surface_filter_(params_.surface_filter),
      tracker_(params_.tracker),
      surface_source_(params_.model.surface_source) {}

void StairGeometryStage::setSurfaceSource(stairnet::SurfaceSource source) {
  stairnet::StairModelParams model = fusion_.params();
  if (model.surface_source == source) return;
  model.surface_source = source;
  fusion_.setParams(model);
  std::lock_guard<std::mutex> lock(status_mutex_);
  surface_source_ = source;
}

void StairGeometryStage::setStepLimits(double min_rise, double max_rise, double min_run,
                                       double max_run) {
  // From the fusion's parameters, which also hold the surface source in force.
  stairnet::StairModelParams model = fusion_.params();
  if (model.min_rise == min_rise && model.max_rise == max_rise && model.min_run == min_run &&
      model.max_run == max_run) {
    return;
  }
  model.min_rise = min_rise;
  model.max_rise = max_rise;
  model.min_run = min_run;
  model.max_run = max_run;
  fusion_.setParams(model);
  params_.model.min_rise = min_rise;
  params_.model.max_rise = max_rise;
  params_.model.min_run = min_run;
  params_.model.max_run = max_run;
}

void StairGeometryStage::imuCallback(const sensor_msgs::ImuConstPtr& imu) {
  const Eigen::Vector3d accel(imu->linear_acceleration.x, imu->linear_acceleration.y,
                              imu->linear_acceleration.z);
  if (!accel.allFinite() || accel.norm() < 1.0) return;  // free fall or garbage: no "up"
  std::lock_guard<std::mutex> lock(imu_mutex_);
  if (!have_imu_ || imu->header.frame_id != imu_frame_) {
    imu_accel_ = accel;
  } else {
    // First-order low-pass: walking shakes the accelerometer, gravity stays.
    const double dt = std::max(0.0, (imu->header.stamp - imu_stamp_).toSec());
    const double alpha = 1.0 - std::exp(-dt / std::max(1e-3, params_.imu_time_constant));
    imu_accel_ += alpha * (accel - imu_accel_);
  }
  imu_frame_ = imu->header.frame_id;
  imu_stamp_ = imu->header.stamp;
  have_imu_ = true;
}

FrameGeometry StairGeometryStage::frameGeometry(const std_msgs::Header& camera_header) {
  FrameGeometry geometry;
  geometry.frame_id = camera_header.frame_id;
  std::string problem;
  if (tf_) {
    try {
      const geometry_msgs::TransformStamped t =
          lookupWithin(*tf_, params_.target_frame, camera_header.frame_id, camera_header.stamp,
                       params_.tf_timeout);
      geometry.frame_id = params_.target_frame;
      geometry.target_from_camera = tf2::transformToEigen(t);
      geometry.gravity = -Eigen::Vector3d::UnitZ();
      geometry.source = GravitySource::kTf;
      const std::string& gravity_frame = params_.gravity_frame;
      if (!gravity_frame.empty() && gravity_frame != params_.target_frame) {
        const std::string fallback = "gravity from " + params_.target_frame + "'s -z: ";
        // A gravity frame tf has never heard of (a robot without odometry) costs no wait.
        if (!tf_->_frameExists(gravity_frame)) {
          problem = fallback + "tf has no frame " + gravity_frame;
        } else {
          try {
            const geometry_msgs::TransformStamped g = lookupWithin(
                *tf_, params_.target_frame, gravity_frame, camera_header.stamp, params_.tf_timeout);
            geometry.gravity = -(tf2::transformToEigen(g).linear() * Eigen::Vector3d::UnitZ());
          } catch (const tf2::TransformException& error) {
            problem = fallback + "no tf " + params_.target_frame + " <- " + gravity_frame + ": " +
                      error.what();
          }
        }
      }
    } catch (const tf2::TransformException& error) {
      problem =
          "no tf " + params_.target_frame + " <- " + camera_header.frame_id + ": " + error.what();
    }
  } else {
    problem = "tf disabled";
  }
  if (geometry.source == GravitySource::kNone) {
    std::lock_guard<std::mutex> lock(imu_mutex_);
    const bool fresh =
        have_imu_ && std::abs((camera_header.stamp - imu_stamp_).toSec()) <= params_.imu_max_age;
    if (fresh) {
      // The accelerometer reads the reaction to gravity: up. Its frame's rotation to the camera
      // from tf when there is one, else the D435i's IMU frames share the optical orientation.
      Eigen::Matrix3d camera_from_imu = Eigen::Matrix3d::Identity();
      if (tf_ && imu_frame_ != camera_header.frame_id) {
        try {
          camera_from_imu = tf2::transformToEigen(tf_->lookupTransform(camera_header.frame_id,
                                                                       imu_frame_, ros::Time(0)))
                                .linear();
        } catch (const tf2::TransformException&) {
        }
      }
      geometry.gravity = -(camera_from_imu * imu_accel_).normalized();
      geometry.source = GravitySource::kImu;
    }
  }
  std::lock_guard<std::mutex> lock(status_mutex_);
  tf_problem_ = problem;
  last_source_ = geometry.source;
  return geometry;
}

bool StairGeometryStage::process(const stairnet::Detection& detection,
                                 const stairnet::PinholeIntrinsics& depth_intrinsics,
                                 const cv::Size& color_size, const std_msgs::Header& camera_header,
                                 StairModel& model, visualization_msgs::MarkerArray* markers,
                                 StairModel* tracked, const cv::Mat* depth) {
  if (!params_.enabled) return false;
  stairnet::Stopwatch watch;
  if (!last_stamp_.isZero() && camera_header.stamp < last_stamp_) {
    // A looped or restarted bag: the tracks belong to a time that has not happened yet, and
    // would never time out; start over, as tf's listener clears its buffer.
    ROS_WARN(
        "stair geometry: image stamp %.3f s is %.3f s before the previous one (time jumped "
        "back): tracker reset",
        camera_header.stamp.toSec(), (last_stamp_ - camera_header.stamp).toSec());
    tracker_.reset();
    last_track_id_ = 0;
    ++time_jump_resets_;
  }
  last_stamp_ = camera_header.stamp;
  const FrameGeometry geometry = frameGeometry(camera_header);
  stairnet::StairObservation observation;
  observation.clouds = &detection.clouds;
  observation.lines = &detection.lines;
  observation.intrinsics = depth_intrinsics;
  observation.line_image_size = color_size;
  observation.target_from_camera = geometry.target_from_camera;
  observation.gravity = geometry.gravity;
  observation.gravity_aligned = geometry.source != GravitySource::kNone;
  observation.depth = depth;
  fusion_.estimate(observation, estimate_);
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    depth_problem_ = fusion_.depthProblem();
  }
  target_from_camera_ = geometry.target_from_camera;

  // The whole message moves into the geometry's frame (lines' 3D endpoints too) and carries the
  // image's stamp.
  model.header.stamp = camera_header.stamp;
  model.header.frame_id = geometry.frame_id;
  for (StairLine& line : model.lines) {
    moveLinePoint(line.start, geometry.target_from_camera);
    moveLinePoint(line.end, geometry.target_from_camera);
  }
  fillGeometryFields(estimate_, model);
  stairnet::computeFootholds(estimate_, params_.footholds, footholds_);
  fillFootholdFields(footholds_, model);
  std::string foothold_problem;
  if (stairnet::marginsLeaveNoRegion(footholds_)) {
    std::ostringstream text;
    text << "foothold margins leave no region on any of the " << footholds_.size()
         << " steps: ~foothold_front_margin " << params_.footholds.front_margin
         << " + ~foothold_back_margin " << params_.footholds.back_margin << " m (+ "
         << params_.footholds.sigma_k << " sigma, ~foothold_sigma_k) or ~foothold_side_margin "
         << params_.footholds.side_margin << " m are too large for these treads";
    foothold_problem = text.str();
  }
  model.detected = model.detected || estimate_.detected;
  if (estimate_.detected)
    model.confidence = std::max(model.confidence, toFloat(estimate_.confidence));

  std_msgs::Header geometry_header = camera_header;
  geometry_header.frame_id = geometry.frame_id;
  if (markers) appendGeometryMarkers(estimate_, geometry_header, 0, false, *markers);
  foothold_header_ = geometry_header;
  tracked_footholds_.clear();

  bool have_tracked = false;
  std::string tracking_problem;
  if (params_.track && tracked && geometry.source == GravitySource::kTf && tf_) {
    try {
      const Eigen::Isometry3d fixed_from_target =
          tf2::transformToEigen(lookupWithin(*tf_, params_.fixed_frame, params_.target_frame,
                                             camera_header.stamp, params_.tf_timeout));
      const stairnet::StairEstimate in_fixed = transformEstimate(estimate_, fixed_from_target);
      const Eigen::Vector3d robot = fixed_from_target.translation();
      last_track_id_ = tracker_.update(in_fixed, camera_header.stamp.toSec(), robot);
      have_tracked = tracker_.tracked(tracked_, robot);
      *tracked = StairModel();
      tracked->header.stamp = camera_header.stamp;
      tracked->header.frame_id = params_.fixed_frame;
      // Also without a tracked stair: NaN geometry and an identity pose, as per frame.
      fillGeometryFields(tracked_, *tracked);
      if (have_tracked) {
        stairnet::computeFootholds(tracked_, params_.footholds, tracked_footholds_);
        fillFootholdFields(tracked_footholds_, *tracked);
        // A track merges detections of either source: no single evidence to report.
        tracked->source = StairModel::SOURCE_NONE;
        for (StairStep& step : tracked->steps) step.source = StairStep::SOURCE_NONE;
        tracked->detected = true;
        tracked->confidence = toFloat(tracked_.confidence);
      }
      tracked->inference_ms = model.inference_ms;
      tracked->postprocess_ms = model.postprocess_ms;
      std_msgs::Header fixed_header = camera_header;
      fixed_header.frame_id = params_.fixed_frame;
      if (markers) appendGeometryMarkers(tracked_, fixed_header, 10, true, *markers);
      tracked_foothold_header_ = fixed_header;
      have_tracked = true;  // publish "nothing tracked" too, so subscribers see the loss
    } catch (const tf2::TransformException& error) {
      tracking_problem =
          "no tf " + params_.fixed_frame + " <- " + params_.target_frame + ": " + error.what();
    }
  } else if (params_.track && tracked) {
    tracking_problem = "tracking needs tf " + params_.fixed_frame + " <- " + params_.target_frame;
  }
  std::lock_guard<std::mutex> lock(status_mutex_);
  tracking_problem_ = tracking_problem;
  foothold_problem_ = foothold_problem;
  last_geometry_ms_ = watch.lap();
  ++frames_;
  return have_tracked;
}

std::string StairGeometryStage::setFootholdParams(const stairnet::FootholdParams& footholds) {
  std::string problem = footholdParamsProblem(footholds);
  if (problem.empty()) params_.footholds = footholds;
  return problem;
}

void StairGeometryStage::appendFootholdMarkers(visualization_msgs::MarkerArray& markers) const {
  stairnet_ros::appendFootholdMarkers(footholds_, foothold_header_, "footholds", markers);
  if (!tracked_foothold_header_.frame_id.empty()) {
    stairnet_ros::appendFootholdMarkers(tracked_footholds_, tracked_foothold_header_,
                                        "tracked_footholds", markers);
  }
}

bool StairGeometryStage::filterClouds(stairnet::SurfaceClouds& clouds) {
  return params_.enabled && params_.filter_clouds &&
         surface_filter_.apply(estimate_, target_from_camera_, clouds);
}

void StairGeometryStage::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  using diagnostic_msgs::DiagnosticStatus;
  if (!params_.enabled) {
    status.summary(DiagnosticStatus::OK, "3D stair model disabled (~stair_geometry: false)");
    return;
  }
  if (frames_ == 0) {
    status.summary(DiagnosticStatus::OK, "no frame yet");
  } else if (last_source_ == GravitySource::kNone) {
    status.summary(DiagnosticStatus::WARN,
                   "no gravity (no tf to " + params_.target_frame +
                       ", no recent IMU): stair geometry in the camera frame, up from the treads");
  } else if (surface_source_ == stairnet::SurfaceSource::kDepth && !depth_problem_.empty()) {
    status.summary(DiagnosticStatus::WARN, "no depth-only stair: " + depth_problem_);
  } else if (!tracking_problem_.empty()) {
    status.summary(DiagnosticStatus::WARN, tracking_problem_);
  } else {
    status.summary(DiagnosticStatus::OK,
                   std::string("gravity from ") + gravitySourceName(last_source_));
  }
  if (!foothold_problem_.empty()) status.mergeSummary(DiagnosticStatus::WARN, foothold_problem_);
  status.add("gravity source", gravitySourceName(last_source_));
  status.add("gravity frame",
             params_.gravity_frame.empty() ? params_.target_frame : params_.gravity_frame);
  status.add("target frame", params_.target_frame);
  status.add("fixed frame", params_.fixed_frame);
  if (!tf_problem_.empty()) status.add("tf", tf_problem_);
  status.add("surface source", stairnet::surfaceSourceName(surface_source_));
  if (!depth_problem_.empty()) status.add("depth surfaces", depth_problem_);
  status.add("geometry ms", last_geometry_ms_);
  status.add("tracked stair id", last_track_id_);
  status.add("tracks", tracker_.trackCount());
  status.add("tracker resets (time jumped back)", time_jump_resets_);
}

void fillGeometryFields(const stairnet::StairEstimate& e, StairModel& model) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  model.stair_id = e.stair_id;
  model.gravity_aligned = e.gravity_aligned;
  model.direction = static_cast<std::uint8_t>(e.direction);
  model.step_count = static_cast<std::uint32_t>(e.step_count);
  model.mean_rise = e.detected ? toFloat(e.mean_rise) : nan;
  model.mean_run = e.detected ? toFloat(e.mean_run) : nan;
  model.width = e.detected ? toFloat(e.width) : nan;
  model.mean_rise_stddev = e.detected ? toFloat(e.mean_rise_stddev) : nan;
  model.mean_run_stddev = e.detected ? toFloat(e.mean_run_stddev) : nan;
  model.distance_to_first_step = e.detected ? toFloat(e.distance_to_first_step) : nan;
  if (e.detected) {
    model.stair_pose.position = toPoint(e.stair_pose.translation());
    const Eigen::Quaterniond q(e.stair_pose.linear());
    model.stair_pose.orientation.x = q.x();
    model.stair_pose.orientation.y = q.y();
    model.stair_pose.orientation.z = q.z();
    model.stair_pose.orientation.w = q.w();
  } else {
    model.stair_pose = geometry_msgs::Pose();
    model.stair_pose.orientation.w = 1.0;
  }
  model.source = static_cast<std::uint8_t>(e.detected ? e.source : stairnet::EvidenceSource::kNone);
  model.drop_off = e.detected && e.drop_off;
  model.drop_edge_start = toPoint(
      model.drop_off ? e.drop_edge_start : Eigen::Vector3d::Constant(stairnet::kNotEstimated));
  model.drop_edge_end = toPoint(
      model.drop_off ? e.drop_edge_end : Eigen::Vector3d::Constant(stairnet::kNotEstimated));
  model.drop_height = model.drop_off ? toFloat(e.drop_height) : nan;
  model.steps.clear();
  if (!e.detected) return;
  for (const stairnet::StairStepEstimate& s : e.steps) {
    StairStep step;
    step.index = static_cast<std::uint32_t>(s.index);
    step.rise = toFloat(s.rise);
    step.run = toFloat(s.run);
    step.width = toFloat(s.width);
    step.rise_stddev = toFloat(s.rise_stddev);
    step.run_stddev = toFloat(s.run_stddev);
    step.width_stddev = toFloat(s.width_stddev);
    step.nosing_start = toPoint(s.nosing_start);
    step.nosing_end = toPoint(s.nosing_end);
    if (s.has_tread) {
      const Eigen::Vector4d c = s.tread_plane.coefficients();
      for (int i = 0; i < 4; ++i) step.tread_plane[static_cast<std::size_t>(i)] = c[i];
    }
    if (s.has_riser) {
      const Eigen::Vector4d c = s.riser_plane.coefficients();
      for (int i = 0; i < 4; ++i) step.riser_plane[static_cast<std::size_t>(i)] = c[i];
    }
    step.tread_point_count = static_cast<std::uint32_t>(s.tread_point_count);
    step.riser_point_count = static_cast<std::uint32_t>(s.riser_point_count);
    step.source = static_cast<std::uint8_t>(s.source);
    model.steps.push_back(step);
  }
}

void appendGeometryMarkers(const stairnet::StairEstimate& e, const std_msgs::Header& header,
                           int id_base, bool tracked, visualization_msgs::MarkerArray& markers) {
  using visualization_msgs::Marker;
  Marker treads, nosings, axes;
  for (Marker* m : {&treads, &nosings, &axes}) {
    m->header = header;
    m->ns = "stair_geometry";
    m->pose.orientation.w = 1.0;
    m->action = e.detected ? Marker::ADD : Marker::DELETE;
  }
  treads.id = id_base;
  nosings.id = id_base + 1;
  axes.id = id_base + 2;
  treads.type = Marker::TRIANGLE_LIST;
  treads.scale.x = treads.scale.y = treads.scale.z = 1.0;
  treads.color = tracked ? color(0.2f, 0.8f, 0.3f, 0.35f) : color(0.9f, 0.8f, 0.2f, 0.35f);
  nosings.type = Marker::LINE_LIST;
  nosings.scale.x = tracked ? 0.03 : 0.02;
  nosings.color = tracked ? color(0.1f, 0.9f, 0.2f, 1.0f) : color(1.0f, 0.6f, 0.0f, 1.0f);
  axes.type = Marker::LINE_LIST;
  axes.scale.x = 0.015;
  if (e.detected) {
    const Eigen::Vector3d climb = e.climbDirection();
    for (const stairnet::StairStepEstimate& s : e.steps) {
      nosings.points.push_back(toPoint(s.nosing_start));
      nosings.points.push_back(toPoint(s.nosing_end));
      // The tread from its nosing back by its run (or as far as it was seen).
      double depth = std::isfinite(s.run) ? s.run : s.visible_depth;
      if (!std::isfinite(depth) || depth <= 0.0)
        depth = std::isfinite(e.mean_run) ? e.mean_run : 0.25;
      const Eigen::Vector3d a = s.nosing_start, b = s.nosing_end;
      const Eigen::Vector3d c = b + depth * climb, d = a + depth * climb;
      for (const Eigen::Vector3d& p : {a, b, c, a, c, d}) treads.points.push_back(toPoint(p));
    }
    const Eigen::Vector3d origin = e.stair_pose.translation();
    const std_msgs::ColorRGBA axis_colors[3] = {color(1, 0, 0, 1), color(0, 1, 0, 1),
                                                color(0, 0, 1, 1)};
    for (int i = 0; i < 3; ++i) {
      axes.points.push_back(toPoint(origin));
      axes.points.push_back(toPoint(origin + 0.3 * e.stair_pose.linear().col(i)));
      axes.colors.push_back(axis_colors[i]);
      axes.colors.push_back(axis_colors[i]);
    }
    // An empty list marker is invalid in rviz: keep it away when nothing went in.
    if (treads.points.empty()) treads.action = Marker::DELETE;
    if (nosings.points.empty()) nosings.action = Marker::DELETE;
  }
  markers.markers.push_back(treads);
  markers.markers.push_back(nosings);
  markers.markers.push_back(axes);
}

}  // namespace stairnet_ros
