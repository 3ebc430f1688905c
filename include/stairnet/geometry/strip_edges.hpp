#pragma once

#include <cstdint>
#include <vector>

#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

// One edge of a surface along an axis of the stair frame (a tread's front or back along the
// climbing axis, a riser's bottom or top along up): its position (metres), one-sigma
// uncertainty, and whether it is the image border rather than the surface's own edge.
struct AxisEdge {
  double value = kNotEstimated;
  double stddev = kNotEstimated;
  bool at_border = false;
};

// A surface's points re-projected onto its plane, in the stair frame: along the edges' axis,
// across it (lateral), whether the pixel touches the image border, and whether the measured
// depth agrees with the plane.
struct StripPointsView {
  const std::vector<float>* along = nullptr;
  const std::vector<float>* lateral = nullptr;
  const std::vector<std::uint8_t>* on_border = nullptr;
  const std::vector<std::uint8_t>* on_plane = nullptr;
};

// A tread's front and back (a riser's bottom and top) run across its whole width, so they are
// measured again in lateral strips: a mask spilling past an edge at one end (over an open stair
// side, onto a wall) moves a few strips' edges, not the surface's.
//
// Each strip's own edge is the image border when more than a quarter of its points near the
// edge touch the border; the surface's edge is the border when most strips' are (its value is
// kept then). A strip's edge sticks out when it lies more than kStripOutlier (or 3 sigma) past
// the median of the strips' edges. Sticking-out strips are spill when they are at most
// kMaxSpillShare of the strips, or when the depth of most of their points near the edge is off
// the plane; otherwise they are the surface itself (the rest of it hidden, e.g. behind a box).
// When some strips are spill or the border, the edge is measured again on the points of the
// others together (lowerEdge/upperEdge: many points per quantile band, where one strip at a
// grazing view holds only a row or two of pixels near its edge).
class StripEdgeEstimator {
 public:
  static constexpr double kStripWidth = 0.05;
  static constexpr int kMinStripPoints = 12;
  static constexpr int kMinStrips = 3;
  static constexpr int kMaxStrips = 1000;  // 50 m at kStripWidth
  static constexpr double kStripOutlier = 0.03;
  static constexpr double kMaxSpillShare = 0.15;

  // lateral_low < lateral_high: the surface's lateral extent. lower / upper come in measured on
  // all points (value, stddev) and go out refined, with at_border set. False (edges untouched)
  // when the surface is too narrow or sparse for kMinStrips strips.
  bool refine(const StripPointsView& points, double lateral_low, double lateral_high,
              AxisEdge& lower, AxisEdge& upper);

 private:
  struct StripPoint {
    float along;
    bool on_border;
    bool on_plane;
  };
  struct StripSide {
    double edge = kNotEstimated;  // NaN: too few points, or the image border
    bool at_border = false;
    bool supported = true;  // most points near the edge lie on the plane
  };
  void combine(int side, int measured, int at_border, AxisEdge& edge);

  std::vector<int> offsets_;  // strip k's points: points_[offsets_[k], offsets_[k + 1])
  std::vector<int> cursor_;
  std::vector<std::uint16_t> strip_of_point_;
  std::vector<StripPoint> points_;
  std::vector<StripSide> sides_;  // per strip, lower then upper
  std::vector<float> edges_;
  std::vector<float> values_;
};

}  // namespace stairnet
