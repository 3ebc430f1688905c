#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/depth_lookup.hpp"
#include "stairnet/geometry/footholds.hpp"
#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/geometry/stair_model.hpp"
#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/geometry/stair_surface_filter.hpp"
#include "stairnet/geometry/stair_tracker.hpp"
#include "stairnet/pipeline.hpp"

namespace stairnet {

struct StairPerceptionParams {
  // Network outputs -> lines, cells, class mask, riser/tread clouds.
  PostProcessParams post;
  // A frame counts as "detected" with a stair line, a 3D stair, or when at least this fraction
  // of its pixels is riser or tread.
  double min_surface_fraction = 0.02;
  // Line endpoints in 3D: the median depth over this fraction of the line next to each end,
  // within endpoint_window_radius depth pixels of it.
  double endpoint_fraction = 0.15;
  int endpoint_window_radius = 2;
  // The 3D stair model on frames with depth: the per-frame stair, its footholds, the cloud
  // filter and the tracker.
  bool stair_model = true;
  StairModelParams model;
  FootholdParams footholds;
  // The clouds keep only the points on the frame's 3D stair surfaces (StairSurfaceFilter);
  // frames without a stair give empty clouds.
  bool filter_clouds = false;
  StairSurfaceFilterParams surface_filter;
  bool track = true;
  StairTrackerParams tracker;
};

// Where the camera was for one frame.
struct FramePose {
  // The frame's time (seconds, the image's stamp): the tracker's clock. A time earlier than the
  // previous frame's (a looped recording) resets the tracker.
  double time = 0.0;
  // Pose of the depth camera's optical frame in the target frame, the frame the per-frame
  // stair and the lines' 3D endpoints are reported in (identity: the camera frame).
  Eigen::Isometry3d target_from_camera = Eigen::Isometry3d::Identity();
  // Gravity in the target frame. Unknown: "up" comes from the treads (the camera's +y is the
  // hint), the depth gives no surfaces and nothing is tracked.
  std::optional<Eigen::Vector3d> gravity;
  // The target frame's pose in the fixed frame (odom) the tracker works in; without it (or
  // without gravity) nothing is tracked.
  std::optional<Eigen::Isometry3d> fixed_from_target;
};

// A stair line's 3D endpoints in the target frame (NaN where no valid depth is near an end).
struct LineEndpoints {
  Eigen::Vector3d start = Eigen::Vector3d::Constant(kNotEstimated);
  Eigen::Vector3d end = Eigen::Vector3d::Constant(kNotEstimated);
};

// Why the tracker did or did not run on a frame.
enum class TrackingState {
  kOff,           // StairPerceptionParams::track false, or no 3D stair model on this frame
  kNoFixedFrame,  // no gravity or no fixed_from_target: nothing tracked
  kTracked,       // the tracker ran (tracked_stair may still hold no stair)
};

struct PerceptionTimings {
  StageTimings network;  // the pipeline's stages (zero for a detection made elsewhere)
  double line_endpoints_ms = 0.0;
  double stair_model_ms = 0.0;  // StairModelFusion
  double footholds_ms = 0.0;
  double cloud_filter_ms = 0.0;
  double tracking_ms = 0.0;  // tracker update, tracked stair and its footholds
  double total_ms = 0.0;     // the whole process() call
};

// Everything found in one frame. Valid until the next process() call.
struct FrameResult {
  Detection detection;  // lines, cells, class mask, depth estimate, the masks' clouds
  // The frame's depth in colour-image coordinates (empty without depth); `depth_valid`: it has
  // valid pixels within the clouds' depth range.
  DepthLookup depth;
  bool depth_valid = false;
  std::vector<LineEndpoints> line_endpoints;  // one per detection.lines entry
  // A line, enough riser/tread pixels or a 3D stair; confidence: the strongest line's or the
  // stair's, whichever is higher.
  bool detected = false;
  float confidence = 0.0f;

  // The 3D stair model (has_stair_model: it ran, i.e. depth and StairPerceptionParams::
  // stair_model). Per frame, in the target frame.
  bool has_stair_model = false;
  StairEstimate stair;
  std::vector<Foothold> footholds;
  // The margins left no region on any tread that has one (FootholdParams too large).
  bool footholds_leave_no_region = false;
  // Why the depth gave no surfaces (StairModelFusion::depthProblem); empty when it did or was
  // not asked for.
  std::string depth_surface_problem;

  // The clouds to publish: the stair's surface points when the filter ran, else the masks'.
  bool clouds_filtered = false;
  SurfaceClouds filtered_clouds;
  const SurfaceClouds& clouds() const {
    return clouds_filtered ? filtered_clouds : detection.clouds;
  }

  // In the fixed frame.
  TrackingState tracking = TrackingState::kOff;
  bool has_tracked_stair = false;
  StairEstimate tracked_stair;
  std::vector<Foothold> tracked_footholds;
  std::uint32_t track_id = 0;  // the track this frame's stair was associated with (0: none)
  bool tracker_reset = false;  // this frame's time was earlier than the previous one's

  PerceptionTimings timings;
};

// One RGB-D frame through the whole chain: the network (Pipeline), the lines' 3D endpoints,
// the 3D stair model (StairModelFusion), its footholds, the cloud filter and the tracker. The
// ROS nodelet, stairnet_stair_eval and the benchmarks all run frames through this. One per
// thread; buffers are kept between frames.
class StairPerception {
 public:
  // Loads the network (throws as Pipeline does).
  StairPerception(const ModelOptions& model, const StairPerceptionParams& params);
  // Without a network: frames come with a detection made elsewhere (processDetection).
  explicit StairPerception(const StairPerceptionParams& params);
  ~StairPerception();

  const StairPerceptionParams& params() const { return params_; }
  // Null without a network.
  Pipeline* pipeline() { return pipeline_.get(); }
  const StairModelFusion& stairModel() const { return fusion_; }
  const StairTracker& tracker() const { return tracker_; }

  // From the next frame on.
  void setPostProcessParams(const PostProcessParams& post);
  void setStepLimits(double min_rise, double max_rise, double min_run, double max_run);
  void setSurfaceSource(SurfaceSource source);
  // Invalid margins (invalidFootholdParam) are refused: returns false, the old ones stay.
  bool setFootholdParams(const FootholdParams& footholds);

  // frame.depth may be empty (then no 3D results). Throws std::logic_error without a network.
  const FrameResult& process(const FrameInput& frame, const FramePose& pose);
  // The same from `detection` (copied): clouds in frame.depth's pixels, lines in frame.image's
  // (frame.image may be empty when the detection has no lines; its size then is the depth's).
  const FrameResult& processDetection(const Detection& detection, const FrameInput& frame,
                                      const FramePose& pose);

 private:
  void processFrame(const FrameInput& frame, const cv::Size& image_size, const FramePose& pose);
  void computeLineEndpoints(const FramePose& pose);
  void estimateStair(const FrameInput& frame, const cv::Size& image_size, const FramePose& pose);
  void track(const FrameInput& frame, const FramePose& pose);

  StairPerceptionParams params_;
  std::unique_ptr<Pipeline> pipeline_;
  StairModelFusion fusion_;
  StairSurfaceFilter surface_filter_;
  StairTracker tracker_;
  std::optional<double> last_time_;
  FrameResult result_;
};

// Fraction of the class mask's pixels that are riser or tread (0 for an empty mask).
double surfaceFraction(const cv::Mat& class_mask);

}  // namespace stairnet
