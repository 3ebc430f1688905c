#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"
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
  void setParams(const FlightExtensionParams& params) { params_ = params; }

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
  // Adds steps one rise and run at a time (climb +1: up the stair, -1: down) to the back or the
  // front of estimate.steps while the depth shows them; returns how many.
  int extendEnd(const FlightExtensionInput& input, const Flight& flight, double climb, bool at_back,
                StairEstimate& estimate);
  // Rays whose measured point lies on a predicted surface patch, of those that reach it
  // (not stopped in front of it by an occluder).
  struct Support {
    int candidates = 0;
    int on_plane = 0;
    // On-plane points that also lie on a surface meeting the patch at an edge.
    int ambiguous = 0;
  };
  // The pixels reaching the horizontal band z = height, x in (x_min, x_max), across the flight.
  Support bandSupport(double height, double x_min, double x_max, const Flight& flight) const;
  // The depth pixels of the predicted step's image box as rays (stair frame) into rays_.
  void sampleRays(const FlightExtensionInput& input, const Eigen::Isometry3d& camera_from_stair,
                  double nosing_x, double height, double rise, double run, double riser_offset,
                  double y_low, double y_high);
  // The planes of the perpendicular surfaces that meet a patch at its two edges (x of risers for
  // a tread, z of treads for a riser); NaN: none. Points on them are no evidence.
  struct Edges {
    double low = kNotEstimated, high = kNotEstimated;
    // Points this close to a plane (metres, or closer than their depth noise) lie on it.
    double band = 0.0;
  };
  // The rays' support of a planar patch (see the definition); treadSupport and riserSupport are
  // its two orientations.
  template <int kNormal, int kAlong>
  Support patchSupport(double position, double facing, double along_min, double along_max,
                       double y_min, double y_max, double separation, const Edges& edges,
                       std::vector<float>* positions, std::vector<float>* along_hits) const;
  // A horizontal patch at `height` (x, y within the limits), the surface one `separation` lower
  // its alternative; the on-plane points' heights go to `heights`, their x on the plane to
  // `fronts`.
  Support treadSupport(double height, double x_min, double x_max, double y_min, double y_max,
                       double separation, const Edges& risers, std::vector<float>* heights,
                       std::vector<float>* fronts) const;
  // A vertical patch at x = `position` facing downstairs, the surface one `separation` farther
  // its alternative; the on-plane points' x go to `positions`.
  Support riserSupport(double position, double z_min, double z_max, double y_min, double y_max,
                       double separation, const Edges& treads, std::vector<float>* positions) const;

  FlightExtensionParams params_;
  // Per predicted step: its image box's depth pixels as rays from the camera in the stair
  // frame, the camera there, and the pixels each sample stands for.
  std::vector<Eigen::Vector3f> rays_;
  Eigen::Vector3f camera_ = Eigen::Vector3f::Zero();
  double point_weight_ = 1.0;
  std::vector<float> tread_heights_;
  std::vector<float> tread_fronts_;
  std::vector<float> riser_positions_;
};

}  // namespace stairnet
