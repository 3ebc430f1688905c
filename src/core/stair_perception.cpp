#include "stairnet/stair_perception.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stairnet/class_mask.hpp"
#include "stairnet/geometry/foothold_depth_check.hpp"
#include "stairnet/stopwatch.hpp"

namespace stairnet {
namespace {

PipelineConfig pipelineConfig(const ModelOptions& model, const StairPerceptionParams& params) {
  PipelineConfig config;
  config.model = model;
  config.post = params.post;
  return config;
}

// The 3D point at a line end: the median depth next to it, back-projected (camera frame).
Eigen::Vector3d endpoint(const DepthLookup& depth, cv::Point2f end, cv::Point2f other,
                         const StairPerceptionParams& params) {
  const float z =
      depth.medianNearStart(end, other, params.endpoint_fraction, params.endpoint_window_radius);
  if (std::isnan(z)) return Eigen::Vector3d::Constant(kNotEstimated);
  const cv::Point3f p = depth.backProject(end, z);
  return Eigen::Vector3d(p.x, p.y, p.z);
}

}  // namespace

double surfaceFraction(const cv::Mat& class_mask) {
  if (class_mask.empty()) {
    return 0.0;
  }
  // The two classes are adjacent values: one unsigned comparison per pixel, which vectorizes
  // (the two comparisons with || did not).
  static_assert(kTread == kRiser + 1, "surface classes must be adjacent");
  std::size_t surface = 0;
  for (int row = 0; row < class_mask.rows; ++row) {
    const std::uint8_t* classes = class_mask.ptr<std::uint8_t>(row);
    std::uint32_t row_surface = 0;
    for (int col = 0; col < class_mask.cols; ++col) {
      row_surface += static_cast<std::uint8_t>(classes[col] - kRiser) <= 1 ? 1u : 0u;
    }
    surface += row_surface;
  }
  return static_cast<double>(surface) / class_mask.total();
}

StairPerception::StairPerception(const ModelOptions& model, const StairPerceptionParams& params)
    : StairPerception(params) {
  pipeline_ = std::make_unique<Pipeline>(pipelineConfig(model, params_));
}

StairPerception::StairPerception(const StairPerceptionParams& params)
    : params_(params),
      fusion_(params.model),
      surface_filter_(params.surface_filter),
      tracker_(params.tracker) {}

StairPerception::~StairPerception() = default;

void StairPerception::setPostProcessParams(const PostProcessParams& post) {
  params_.post = post;
  if (pipeline_) pipeline_->postProcessor().setParams(post);
}

void StairPerception::setStepLimits(double min_rise, double max_rise, double min_run,
                                    double max_run) {
  StairModelParams& model = params_.model;
  if (model.min_rise == min_rise && model.max_rise == max_rise && model.min_run == min_run &&
      model.max_run == max_run) {
    return;
  }
  model.min_rise = min_rise;
  model.max_rise = max_rise;
  model.min_run = min_run;
  model.max_run = max_run;
  fusion_.setParams(model);
}

void StairPerception::setSurfaceSource(SurfaceSource source) {
  if (params_.model.surface_source == source) return;
  params_.model.surface_source = source;
  fusion_.setParams(params_.model);
}

bool StairPerception::setFootholdParams(const FootholdParams& footholds) {
  if (invalidFootholdParam(footholds)) return false;
  params_.footholds = footholds;
  return true;
}

const FrameResult& StairPerception::process(const FrameInput& frame, const FramePose& pose) {
  if (!pipeline_) {
    throw std::logic_error("StairPerception::process needs a network (processDetection without)");
  }
  Stopwatch total;
  pipeline_->process(frame, result_.detection);
  result_.timings = PerceptionTimings();
  result_.timings.network = result_.detection.timings;
  processFrame(frame, frame.image.size(), pose);
  result_.timings.total_ms = total.lap();
  return result_;
}

const FrameResult& StairPerception::processDetection(const Detection& detection,
                                                     const FrameInput& frame,
                                                     const FramePose& pose) {
  Stopwatch total;
  result_.detection = detection;
  result_.timings = PerceptionTimings();
  const cv::Size image_size = frame.image.empty() ? frame.depth.size() : frame.image.size();
  processFrame(frame, image_size, pose);
  result_.timings.total_ms = total.lap();
  return result_;
}

void StairPerception::processFrame(const FrameInput& frame, const cv::Size& image_size,
                                   const FramePose& pose) {
  FrameResult& r = result_;
  const bool with_depth = !frame.depth.empty();
  if (with_depth) {
    r.depth.reset(frame.depth, frame.depth_intrinsics, image_size, params_.post.cloud.min_depth,
                  params_.post.cloud.max_depth);
    r.depth_valid = r.depth.hasValid(4);
  } else {
    r.depth = DepthLookup();
    r.depth_valid = false;
  }
  Stopwatch watch;
  computeLineEndpoints(pose);
  r.timings.line_endpoints_ms = watch.lap();

  float best_line = 0.0f;
  for (const StairLine& line : r.detection.lines) best_line = std::max(best_line, line.confidence);
  r.detected = !r.detection.lines.empty() ||
               surfaceFraction(r.detection.class_mask) >= params_.min_surface_fraction;
  r.confidence = best_line;

  r.has_stair_model = with_depth && params_.stair_model;
  r.stair.clear();
  r.footholds.clear();
  r.footholds_leave_no_region = false;
  r.depth_surface_problem.clear();
  r.clouds_filtered = false;
  r.tracking = TrackingState::kOff;
  r.has_tracked_stair = false;
  r.tracked_stair.clear();
  r.tracked_footholds.clear();
  r.track_id = 0;
  r.tracker_reset = false;
  if (!r.has_stair_model) return;

  estimateStair(frame, image_size, pose);
  r.detected = r.detected || r.stair.detected;
  if (r.stair.detected)
    r.confidence = std::max(r.confidence, static_cast<float>(r.stair.confidence));
  track(frame, pose);
}

void StairPerception::computeLineEndpoints(const FramePose& pose) {
  FrameResult& r = result_;
  r.line_endpoints.resize(r.detection.lines.size());
  for (std::size_t i = 0; i < r.detection.lines.size(); ++i) {
    LineEndpoints& ends = r.line_endpoints[i];
    if (r.depth.empty()) {
      ends = LineEndpoints();
      continue;
    }
    const StairLine& line = r.detection.lines[i];
    ends.start = endpoint(r.depth, line.start, line.end, params_);
    ends.end = endpoint(r.depth, line.end, line.start, params_);
    for (Eigen::Vector3d* p : {&ends.start, &ends.end}) {
      if (p->allFinite()) *p = pose.target_from_camera * *p;
    }
  }
}

void StairPerception::estimateStair(const FrameInput& frame, const cv::Size& image_size,
                                    const FramePose& pose) {
  FrameResult& r = result_;
  StairObservation observation;
  observation.clouds = &r.detection.clouds;
  observation.lines = &r.detection.lines;
  observation.intrinsics = frame.depth_intrinsics;
  observation.line_image_size = image_size;
  observation.target_from_camera = pose.target_from_camera;
  // Unknown gravity: the camera's +y (down in a roughly level camera) is only a hint.
  observation.gravity =
      pose.gravity ? *pose.gravity : pose.target_from_camera.linear() * Eigen::Vector3d::UnitY();
  observation.gravity_aligned = pose.gravity.has_value();
  observation.depth = &frame.depth;

  Stopwatch watch;
  fusion_.estimate(observation, r.stair);
  r.depth_surface_problem = fusion_.depthProblem();
  r.timings.stair_model_ms = watch.lap();

  computeFootholds(r.stair, params_.footholds, r.footholds);
  // Each region checked against the measured depth.
  FootholdDepthView foothold_view;
  foothold_view.depth = &frame.depth;
  foothold_view.intrinsics = frame.depth_intrinsics;
  foothold_view.frame_from_camera = pose.target_from_camera;
  checkFootholdsAgainstDepth(r.stair, params_.footholds, foothold_view, r.footholds);
  r.footholds_leave_no_region = marginsLeaveNoRegion(r.footholds);
  r.timings.footholds_ms = watch.lap();

  if (params_.filter_clouds) {
    r.clouds_filtered = surface_filter_.apply(r.stair, pose.target_from_camera, r.detection.clouds,
                                              r.filtered_clouds);
    r.timings.cloud_filter_ms = watch.lap();
  }
}

void StairPerception::track(const FrameInput& frame, const FramePose& pose) {
  FrameResult& r = result_;
  if (last_time_ && pose.time < *last_time_) {
    // A looped or restarted recording: the tracks belong to a time that has not happened yet
    // and would never time out. Start over.
    tracker_.reset();
    r.tracker_reset = true;
  }
  last_time_ = pose.time;
  if (!params_.track) return;
  if (!pose.gravity || !pose.fixed_from_target) {
    r.tracking = TrackingState::kNoFixedFrame;
    return;
  }
  Stopwatch watch;
  const Eigen::Isometry3d& fixed_from_target = *pose.fixed_from_target;
  const Eigen::Vector3d robot = fixed_from_target.translation();
  r.track_id = tracker_.update(transformEstimate(r.stair, fixed_from_target), pose.time, robot);
  r.has_tracked_stair = tracker_.tracked(r.tracked_stair, robot);
  if (r.has_tracked_stair) {
    computeFootholds(r.tracked_stair, params_.footholds, r.tracked_footholds);
    // Checked against this frame's depth where it sees them (the fixed frame's camera pose).
    FootholdDepthView view;
    view.depth = &frame.depth;
    view.intrinsics = frame.depth_intrinsics;
    view.frame_from_camera = fixed_from_target * pose.target_from_camera;
    checkTrackedFootholdsAgainstDepth(r.tracked_stair, params_.footholds, view,
                                      r.tracked_footholds);
  }
  r.tracking = TrackingState::kTracked;
  r.timings.tracking_ms = watch.lap();
}

}  // namespace stairnet
