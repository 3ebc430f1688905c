#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

// How far a foot must stay from a tread's edges (metres). Each margin grows by sigma_k times
// the one-sigma uncertainty of the edge it is measured from.
struct FootholdParams {
  double front_margin = 0.04;  // from the nosing (slipping off)
  double back_margin = 0.03;   // from the next riser (the toe hitting it)
  double side_margin = 0.05;   // from the tread's sides (open side or wall)
  double sigma_k = 2.0;
  // Regions shallower (along the climbing direction) or narrower than this are flagged too
  // shallow.
  double min_depth = 0.05;
};

// The first field that is negative, infinite or NaN ("front_margin", "back_margin",
// "side_margin", "sigma_k", "min_depth"), its value in *value; nullptr when all are valid.
const char* invalidFootholdParam(const FootholdParams& params, double* value = nullptr);

// An edge (nosing, or a back edge that was seen) known worse than this (one sigma, metres)
// leaves no usable region: at k = 2 the inset alone would be 6 cm, and such sigmas come from a
// flight that disagrees with itself (a misplaced step, a pulled climbing direction).
constexpr double kMaxEdgeStddev = 0.03;

// Same values as StairStep.msg's FOOTHOLD_* constants.
enum class FootholdStatus : std::uint8_t {
  kOk = 0,
  kEmpty = 1,           // the margins leave nothing of the tread
  kTooShallow = 2,      // shallower or narrower than min_depth
  kBackEdgeHidden = 3,  // the next riser was not seen: the region ends where the view does
  kNoTread = 4,         // the tread's extent is unknown (no run, tread not seen)
  kUncertain = 5,       // an edge is known worse than kMaxEdgeStddev: no usable region
  kNoDepthSupport = 6,  // the measured depth shows no tread under the region (lies beyond it)
  kNotSeen = 7,         // the depth sees none of the region on its tread: nothing checked it
};
const char* footholdStatusName(FootholdStatus status);

// One step's foothold, in the estimate's frame. Polygons are horizontal rectangles at the
// nosing's height, corners counter-clockwise seen from above: front right (the nosing_start
// side), back right, back left, front left.
struct Foothold {
  int step_index = 0;
  FootholdStatus status = FootholdStatus::kNoTread;
  bool has_tread = false;
  bool has_region = false;
  std::array<Eigen::Vector3d, 4> tread_polygon;
  std::array<Eigen::Vector3d, 4> region;
  // The line across the region's middle, parallel to the nosing (right end first).
  Eigen::Vector3d centre_start = Eigen::Vector3d::Constant(kNotEstimated);
  Eigen::Vector3d centre_end = Eigen::Vector3d::Constant(kNotEstimated);
  // The region's extent along the climbing direction and along the nosing (0 when empty).
  double depth = 0.0;
  double width = 0.0;

  // Usable for a footstep: a region without a flag.
  bool usable() const { return has_region && status == FootholdStatus::kOk; }
};

// The footholds of every step of `estimate`, in its step order, with the edge uncertainties of
// edgeUncertainties (the steps' own sigmas plus the flight's yaw and lattice disagreement).
// Sides marked *_at_border are where the view ends: the region stops there, inset by the side
// margin; a hidden back edge flags the region (kBackEdgeHidden), a nosing or seen back edge
// with a sigma above kMaxEdgeStddev too (kUncertain).
void computeFootholds(const StairEstimate& estimate, const FootholdParams& params,
                      std::vector<Foothold>& footholds);

// True when the estimate had steps with a known tread and the margins left a region on none
// of them (the margins are too large for this stair).
bool marginsLeaveNoRegion(const std::vector<Foothold>& footholds);

}  // namespace stairnet
