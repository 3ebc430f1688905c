#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/depth_surface_classifier.hpp"
#include "stairnet/geometry/flight_extension.hpp"
#include "stairnet/geometry/orientation_relabel.hpp"
#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/geometry/stair_plausibility.hpp"
#include "stairnet/geometry/surface_segmentation.hpp"
#include "stairnet/geometry/surface_source.hpp"
#include "stairnet/stair_line.hpp"
#include "stairnet/surface_cloud.hpp"

namespace stairnet {

struct StairModelParams {
  // Plausibility limits of one step (metres). Neighbouring surfaces farther apart than these do
  // not belong to one flight; a flight is the longest chain of plausible steps.
  double min_rise = 0.05;
  double max_rise = 0.30;
  double min_run = 0.15;
  double max_run = 0.50;
  // A stair of a single step must be at least this wide where both its ends are in view
  // (metres): narrower single "steps" are boxes and clutter.
  double min_single_step_width = 0.5;
  // Tread normals within this angle of up, riser normals within this angle of horizontal.
  double max_tread_tilt_deg = 15.0;
  double max_riser_tilt_deg = 15.0;
  // Treads exactly horizontal and risers exactly vertical (about gravity, or the treads' mean
  // normal without gravity); the tilt limits above then only reject implausible surfaces.
  bool constrain_normals = true;
  // Surfaces need this many pixels at full resolution (divided by stride^2 for strided clouds)
  // and this share of plane inliers.
  int min_surface_pixels = 400;
  double min_inlier_ratio = 0.5;
  // Pixels of one class up to this many (strided) pixels apart are connected (SegmentationParams::
  // max_gap): speckled depth dropouts leave a surface's valid pixels in crumbs. A riser's holes
  // are bridged only where the depth either side agrees: the sensor also drops out at each
  // nosing, where the next riser lies a run farther.
  int tread_max_gap = 2;
  int riser_max_gap = 2;
  // A tread and a riser belong to one step when the riser's top meets the tread's front edge
  // within this distance (metres).
  double surface_match_distance = 0.06;
  // A tread's visible front may lie up to this far off the top of its riser (metres): the
  // network's mask gives a thin tread's front to the riser below it, or the riser's top to the
  // tread (at a grazing view a few pixels are many centimetres). Beyond surface_match_distance
  // the nosing then comes from the riser alone.
  double max_tread_setback = 0.25;
  // Convex stair lines refine the nosing of the tread they lie on when they are this close to
  // the tread's front edge (metres).
  bool use_lines = true;
  double line_match_distance = 0.06;
  // Convex lines also split surfaces of one class that touch across a nosing in the image
  // (risers above the camera, treads of a descending flight) where depth noise hides the gap.
  bool use_split_lines = true;
  // Continue the flight beyond its far end where the depth shows the steps its rise and run
  // predict (FlightExtender): the far steps' surfaces no longer separate in the masks.
  bool extend_flight = true;
  // A step the extension adds needs this share of min_surface_pixels on its predicted tread or
  // riser. The extension counts only the pixels within the depth noise of the predicted plane
  // and apart from the next step's, about 10-25 % fewer than the surface's own pixels: where
  // masks segmented the nearer steps, 1 keeps the extension to the steps they could not; a
  // flight from the depth alone (StairModelFusion sets 0.8 there) leaves the extension the
  // thin lowest treads of a descent and the short far risers of an ascent that 400 pixels show.
  double extension_support_share = 1.0;
  // Before segmenting, give points the class their depth shows where it clearly contradicts the
  // network on a large share of a class (OrientationRelabeler: a flight labelled riser
  // throughout). Needs the observation's depth and gravity.
  bool relabel_by_depth = true;
  OrientationRelabelParams relabel;
  // Which surfaces the model is built from. The estimator itself always uses the observation's
  // clouds; StairModelFusion reads this: the network's masks, the depth surface classifier's
  // labels (a depth-only stair needs two steps of consistent rise and run, or one step with its
  // riser and tread), or both fused. The network alone is the default: the fused model is slower
  // and finds a few more single steps short (docs/stair_model.md).
  SurfaceSource surface_source = SurfaceSource::kNetwork;
  DepthSurfaceParams depth_surfaces;
  // The depth labels' clouds take every depth_cloud_stride-th pixel of every such row (their
  // surfaces are whole-image and large; the plane fits thin them anyway).
  int depth_cloud_stride = 2;
  // Floor for every reported one-sigma uncertainty (calibration, mask edges), metres.
  double min_stddev = 0.002;
  // The cloud's pixel stride; 0 = detect it from the pixels.
  int pixel_stride = 0;
  PlaneFitParams plane_fit;
};

// One frame's input. The clouds' pixels are depth-image pixels with `intrinsics`; the lines
// (optional) are colour-image pixels of an image of line_image_size (empty = the depth size),
// continuous coordinates as the line linker reports them.
struct StairObservation {
  const SurfaceClouds* clouds = nullptr;
  const std::vector<StairLine>* lines = nullptr;
  PinholeIntrinsics intrinsics;
  cv::Size line_image_size;
  // Pose of the depth camera's optical frame in the target frame (e.g. base_link).
  Eigen::Isometry3d target_from_camera = Eigen::Isometry3d::Identity();
  // Gravity in the target frame. With gravity_aligned false it is only a hint (for the optical
  // frame of a roughly level camera: +y) and up is taken from the treads' normals.
  Eigen::Vector3d gravity = -Eigen::Vector3d::UnitZ();
  bool gravity_aligned = true;
  // Optional: the depth image the clouds came from (CV_16UC1 mm or CV_32FC1 m, `intrinsics`).
  // With it, a tread seen without its riser is a step only where its surface ends at its front
  // edge: the floor a mask labels tread goes on past the mask's edge.
  const cv::Mat* depth = nullptr;
  // False where the clouds' labels cannot show a riser: the caller withheld the riser class, or
  // its classifier found none (StairModelFusion's depth-only passes). Otherwise an ascending
  // flight without a riser is refused (Implausibility::kNoRiserInAscent): seen from below a
  // flight shows its risers.
  bool risers_labelled = true;
};

// A measured surface in the stair frame (x climbing, y left, z up; target-frame origin).
// Treads: low/high = front/back edge x; risers: low/high = bottom/top edge z. *_at_border: the
// edge is the image border, not the surface's own.
struct SurfaceSummary {
  SurfaceClass surface = kTread;
  int points = 0;
  double position = 0.0;  // tread height or riser x
  double low = 0.0, high = 0.0, right = 0.0, left = 0.0;
  bool low_at_border = false, high_at_border = false;
  bool right_at_border = false, left_at_border = false;
};

// What the estimator found on the way, for debugging, markers and tests.
struct StairModelDebug {
  std::vector<SurfaceFragment> treads;
  std::vector<SurfaceFragment> risers;
  std::vector<SurfaceSummary> surfaces;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  int stride = 1;
  double segment_ms = 0.0;
  double model_ms = 0.0;
  // Why the last frame's stair was refused (findImplausibility; kNone: it was not).
  Implausibility implausibility = Implausibility::kNone;
};

// Per-step surfaces -> stair model, in the observation's target frame. One estimator per
// thread; buffers are kept between frames. The passes are described in docs/stair_model.md.
class StairModelEstimator {
 public:
  explicit StairModelEstimator(StairModelParams params = {});
  ~StairModelEstimator();
  StairModelEstimator(const StairModelEstimator& other);
  StairModelEstimator& operator=(const StairModelEstimator& other);
  StairModelEstimator(StairModelEstimator&& other) noexcept;
  StairModelEstimator& operator=(StairModelEstimator&& other) noexcept;

  const StairModelParams& params() const { return params_; }
  void setParams(const StairModelParams& params);

  // Throws std::invalid_argument naming the problem (missing clouds, pixel/point count
  // mismatch, invalid intrinsics, zero gravity).
  void estimate(const StairObservation& observation, StairEstimate& estimate);

  const StairModelDebug& debug() const { return debug_; }
  // The last frame's points (target frame) and the fragments' point indices (debugging, tests).
  const SurfacePoints& points(SurfaceClass surface) const;
  const SurfaceSegmenter& segmenter(SurfaceClass surface) const;

 private:
  // The passes' buffers and helpers, kept between frames (src/core/geometry/stair_model/).
  struct State;
  void run(const StairObservation& observation, StairEstimate& estimate);
  void loadObservation(const StairObservation& observation);
  void buildModel(const StairObservation& observation, StairEstimate& estimate);

  StairModelParams params_;
  StairModelDebug debug_;
  std::unique_ptr<State> state_;
};

}  // namespace stairnet
