#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/depth_patch_support.hpp"
#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

struct FlightExtensionParams {
  // A predicted step is added when at least this many depth pixels (full resolution) lie on its
  // predicted tread or riser, and this share of the pixels whose rays cross that surface's
  // extent do.
  int min_surface_pixels = 400;
  double min_on_plane_share = 0.5;
  // A surface's depth must tell it from the next step's: the two lie at least this many depth
  // tolerances apart along the ray, or the pixel is no evidence either way.
  double min_separation_tolerances = 1.0;
  int max_added_steps = 12;
};

// What the extension looks at: the depth image the estimate came from, and its camera in the
// estimate's (target) frame.
struct FlightExtensionInput {
  // CV_16UC1 mm or CV_32FC1 m; without it nothing is added.
  const cv::Mat* depth = nullptr;
  PinholeIntrinsics intrinsics;
  Eigen::Isometry3d target_from_camera = Eigen::Isometry3d::Identity();
};

// Continues a detected flight beyond its far end (the top of an ascending flight, the bottom of
// a descending one) where the depth shows the steps its rise and run predict. At 4-6 m the
// network's masks blur the far steps' classes and edges together or miss them, so the surfaces
// no longer separate in the masks, but each pixel's depth still tells which predicted surface
// its ray ends on: a step is added when enough depth pixels lie on its predicted riser (its
// plane one run farther) or tread (one rise higher or lower), and most pixels whose rays cross
// that surface end on it (not behind it; pixels in front of it are occluders, no evidence).
// A tread-only step whose plane goes on in front of its nosing is the floor or a landing, and
// ends the flight; the nosing must be in the image.
class FlightExtender {
 public:
  explicit FlightExtender(FlightExtensionParams params = FlightExtensionParams());

  // Appends the found steps to estimate.steps (walking order: nearest first, so they go at the
  // end), updates step_count, the point counts, and the rise/run of the step they join; returns
  // how many it added. Needs a detected estimate of >= 2 steps with a known direction and finite
  // mean rise and run; otherwise leaves it unchanged.
  int extend(const FlightExtensionInput& input, StairEstimate& estimate);

  const FlightExtensionParams& params() const { return params_; }
  void setParams(const FlightExtensionParams& params);

 private:
  // The flight's shape and where it is seen from, for one frame (stair frame).
  struct Flight {
    double rise = 0.0, run = 0.0;
    // How far a riser's plane lies behind its nosing (the overhang).
    double riser_offset = 0.0;
    // Sideways extent of the nosings, and the part of it where evidence is taken.
    double y_low = 0.0, y_high = 0.0, y_min = 0.0, y_max = 0.0;
    Eigen::Isometry3d camera_from_stair = Eigen::Isometry3d::Identity();
  };
  using Support = DepthPatchSupport::Support;
  using Edges = DepthPatchSupport::Edges;
  // A predicted step as the depth shows it: where it is, whether its tread and riser are
  // supported, and the measured positions' uncertainties (NaN: predicted).
  struct Candidate {
    double nosing_x = 0.0, height = 0.0;
    bool tread = false, riser = false;
    Support tread_support, riser_support;
    double height_stddev = kNotEstimated, nosing_stddev = kNotEstimated;
  };
  // Adds steps one rise and run at a time (climb +1: up the stair, -1: down) to the back or the
  // front of estimate.steps while the depth shows them; returns how many.
  int extendEnd(const FlightExtensionInput& input, const Flight& flight, double climb, bool at_back,
                StairEstimate& estimate);
  // Whether a sample of the predicted nosing projects into the image.
  bool nosingInView(const FlightExtensionInput& input, const Flight& flight, double nosing_x,
                    double height) const;
  bool refinePrediction(const Flight& flight, double min_points, double& nosing_x, double& height);
  void measureCandidate(const Flight& flight, double min_points, Candidate& candidate);
  bool treadShowsNosing(const Flight& flight, const Candidate& candidate) const;
  StairStepEstimate stepOf(const Flight& flight, const Candidate& candidate,
                           const StairStepEstimate& joined, StairEstimate& estimate) const;
  // The pixels reaching the horizontal band z = height, x in (x_min, x_max), across the flight.
  Support bandSupport(double height, double x_min, double x_max, const Flight& flight) const;

  FlightExtensionParams params_;
  // Per predicted step: its image box's depth pixels as rays from the camera in the stair frame.
  DepthPatchSupport patches_;
  std::vector<float> tread_heights_;
  std::vector<float> tread_fronts_;
  std::vector<float> tread_passes_;
  std::vector<float> riser_positions_;
};

}  // namespace stairnet
