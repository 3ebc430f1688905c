#pragma once

// Lines of points on a foothold's tread plane, read in the depth image, and the scan that finds
// where the depth's support of an edge ends (checkFootholdsAgainstDepth's internals; not
// installed).

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/footholds.hpp"
#include "stairnet/geometry/plane.hpp"

namespace stairnet {
namespace foothold_scan {

// Scan lines (rows across the climb for the front and back, columns along it for the sides)
// are this far apart.
constexpr double kLineStep = 0.005;
// Before a scan goes outward from its start, lines from the region's middle to the start, this
// far apart, must not be off the tread: a support that ends further in (a side spilled far
// onto a sloped surface that crosses the tread's plane near the region's edge) is found there.
constexpr double kInnerStep = 0.02;
// Past a nosing or a side the residual grows at least 0.8 m per metre (the ray meets the riser
// or the ground behind the edge), so a line found off by its threshold may lie up to the
// threshold over that growth past the edge. Behind a nosing or in front of a riser the growth
// is the line's own (LineVerdict::growth), taken as at most 1 (a smaller lag would leave noise
// that delays the line's turn uncovered). The ring reaches kScanSlack beyond the margin, so
// that even at 3 m (a lag of about 4 cm) a tread that goes on past the margin shows it.
constexpr double kMinGrowth = 0.8;
constexpr double kMaxGrowth = 1.0;
constexpr double kScanSlack = 0.08;
// A growing residual passes the threshold by at most a line step's growth (under a centimetre)
// plus noise; one this far above it has jumped.
constexpr double kJumpFactor = 2.0;
constexpr double kJumpMargin = 0.02;
// Scans start this far inside the region (at most half its extent).
constexpr double kScanStart = 0.06;
// The D435's disparity step (1/8 pixel) over its focal length times baseline (383 px, 50 mm):
// a depth z is rounded to steps of z^2 * kDisparityStep / kFocalBaseline.
constexpr double kDisparityStep = 0.125;
constexpr double kFocalBaseline = 19.2;

enum class LineState { kUnknown, kOnPlane, kFarther, kNearer };

struct LineVerdict {
  LineState state = LineState::kUnknown;
  double threshold = 0.0;
  double residual = 0.0;  // the median, metres
  // Metres of the plane one pixel covers across the line (the scan's direction): a jump is
  // found to within half of it.
  double pixel = 0.0;
  // How fast the residual grows past an edge across the line (metres of depth per metre): the
  // ray past the edge meets the riser or wall through it, z / (distance to it across the line).
  double growth = 0.0;
  // How far the stereo matcher's disparity rounding may bias the line's residual: every pixel of
  // a line across the climb may lie at about one depth, so the rounding does not average out
  // over the line (up to half a step, 2.9 cm at 3 m) unless the noise dithers it or the line's
  // depths span several steps (a camera turned against the flight). A residual grown that much
  // more may still read under the threshold.
  double rounding = 0.0;
  // How far inside the line's position (towards the region's middle, by line()'s inward_sign)
  // its pixels see the plane, the median: a pixel's ray meets the plane up to half a pixel off
  // the point it was read for, by as much as 1.5 cm at 3 m along the climb.
  double inward_shift = 0.0;
};

// Samples a region's tread plane in the depth image, in region coordinates: u along the climb
// from the region's front edge, v sideways from its right (nosing_start side) edge.
class TreadPlaneSampler {
 public:
  TreadPlaneSampler(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
                    const Eigen::Isometry3d& frame_from_camera, const Plane& tread_plane,
                    const Foothold& foothold);

  // Measured minus plane depth (metres, camera z) of the pixel that sees the plane at (u, v),
  // and the depth tolerance there: the sensor's (planeTolerance) plus the plane's own error
  // along that ray; false where unknown (behind the camera, outside the image, no depth).
  // seen: where the pixel's ray meets the surface the depth shows, the plane moved `offset`
  // metres of camera z along the rays (the region's own residual), in region coordinates
  // (u, v). At a grazing angle a plane a few millimetres off in height sees the tread
  // centimetres further along the climb than where its ray meets the plane.
  // plane_depth: the plane's camera z along that ray.
  bool residual(double u, double v, double& residual, double& tolerance,
                Eigen::Vector2d* seen = nullptr, double offset = 0.0,
                double* plane_depth = nullptr) const;

  // The depth's noise on this tread, sigma per square metre of range (the z^2 noise), as the
  // region's own pixels show it: it dithers the disparity rounding (LineVerdict::rounding).
  void setNoisePerSquareMetre(double sigma) { noise_per_m2_ = sigma; }

  // The verdict on `count` points from (u, v) in steps of (du, dv), residuals less `offset`.
  // inward_sign: +1 where the region's middle lies at larger u (a line along v) or v (along u)
  // than the line, -1 where at smaller.
  LineVerdict line(double u, double v, double du, double dv, int count, double offset,
                   double inward_sign = 1.0);

  // Whether the point (u, v) on the plane lies in front of the camera and inside the image.
  bool inImage(double u, double v) const;

  // The point (u, v) on the plane, in the region's frame.
  Eigen::Vector3d point(double u, double v) const;

 private:
  bool pixelOf(const Eigen::Vector3d& point, Eigen::Vector2d& pixel) const;

  const cv::Mat& depth_;
  const PinholeIntrinsics& intrinsics_;
  Eigen::Isometry3d camera_from_frame_;
  Eigen::Vector3d camera_;
  Plane plane_, plane_in_camera_;
  Eigen::Vector3d origin_, climb_, lateral_;
  Eigen::Isometry3d frame_from_camera_;
  std::vector<double> residuals_, shifts_;
  double noise_per_m2_ = 0.0;
};

// What one scan found: how far to move the edge in (0: the support reaches past the margin, or
// nothing was seen), -1 where no line of the region is on the tread; and whether the depth
// showed the edge or the support past the margin (false: holes, hidden, out of view).
struct EdgeScan {
  double trim = 0.0;
  bool verified = false;
  bool seen = false;  // any line of the scan had depth on it
  // Where the scan found the edge: the trim before it is clamped at 0 (negative: the edge lies
  // that far outside the margin); NaN where no edge was found.
  double edge_trim = NAN;
};

// The lines of one scan: line_at(offset) at `offset` metres inside the region's edge (negative:
// in the ring outside it), up to `extent` (the region's far side). nearer_is_edge: a nearer
// surface ends the support (a wall beside a side, the riser behind a back edge); for a front it
// is something hiding the tread.
template <typename LineAt>
EdgeScan edgeTrim(LineAt line_at, double start, double extent, double margin, bool nearer_is_edge) {
  EdgeScan scan;
  LineVerdict verdict = line_at(start);
  // Out of view or in a hole this far in (a side said to be at the image border may not be):
  // the scan starts at the first line the depth sees, up to the region's middle.
  while (verdict.state == LineState::kUnknown && start + kLineStep < 0.5 * extent) {
    start += kLineStep;
    verdict = line_at(start);
  }
  scan.seen = verdict.state != LineState::kUnknown;
  if (nearer_is_edge && verdict.state == LineState::kUnknown) return scan;
  // A wall is nearer than the tread beside it, but so is anything hiding the tread: nearer
  // counts as an edge only for sides, and in the ring only past a line on the tread.
  const auto is_edge = [&](const LineVerdict& line) {
    return line.state == LineState::kFarther ||
           (nearer_is_edge && line.state == LineState::kNearer);
  };
  // A line on the tread: the support must reach it from the region's middle (lines beyond the
  // tread nearest the middle are where the support really ends; two in a row, as one line in a
  // hundred is off by noise alone). Nearer inside the region is whatever hides it. Returns the
  // offset of the pair nearest the middle (its verdict in `at`), or -inf where there is none.
  const auto support_break = [&](double from, LineVerdict& at) {
    double found = -INFINITY;
    bool outer_off = false;
    for (double offset = from + kInnerStep; offset < 0.5 * extent; offset += kInnerStep) {
      const LineVerdict inner = line_at(offset);
      const bool off = inner.state == LineState::kFarther;
      if (off && outer_off) {
        found = offset;
        at = inner;
      }
      outer_off = off;
    }
    return found;
  };
  if (verdict.state == LineState::kOnPlane) start = std::max(start, support_break(start, verdict));
  // The edge lies between the line judged off and the one before it. Where the residual grows
  // with the distance past the edge (a riser behind a nosing), the first line off lies up to
  // the threshold's lag past where its pixels see the plane; a residual far above the threshold
  // is a jump (a lower tread, the ground beside the flight, a wall), which the lines cannot lag,
  // but a line's median turns only once half its pixels are past the edge, which may be tilted
  // against the line: a pixel.
  const auto gradual_lag = [](const LineVerdict& line) {
    return kLineStep + line.inward_shift +
           (line.threshold + line.rounding) / std::clamp(line.growth, kMinGrowth, kMaxGrowth);
  };
  const auto trim_after = [&](double edge_offset, const LineVerdict& verdict) {
    const bool jump = std::abs(verdict.residual) > kJumpFactor * verdict.threshold + kJumpMargin;
    const double lag = jump ? kLineStep + verdict.pixel : gradual_lag(verdict);
    scan.edge_trim = edge_offset + lag + margin;
    scan.trim = std::max(0.0, scan.edge_trim);
    scan.verified = true;
    return scan;
  };
  // A front hidden this far in is unverified; a side that starts on something nearer has
  // spilled onto a wall (or whatever hides the tread there) and moves in like one that starts
  // beyond the tread.
  if (verdict.state == LineState::kNearer && !nearer_is_edge) return scan;
  if (verdict.state == LineState::kFarther || verdict.state == LineState::kNearer) {
    // Already off the tread this far inside: the support begins further in, at a line on the
    // tread that the middle reaches (not where a sloped surface beyond the edge crosses the
    // plane, which reads on it for a few lines).
    for (double offset = start + kLineStep; offset < extent; offset += kLineStep) {
      const LineVerdict inner = line_at(offset);
      if (inner.state == LineState::kOnPlane) {
        const double deeper = support_break(offset, verdict);
        if (!(deeper > offset)) return trim_after(offset - kLineStep, verdict);
        offset = deeper;
        continue;
      }
      if (inner.state != LineState::kUnknown) verdict = inner;
    }
    scan.trim = -1.0;
    scan.verified = true;
    return scan;
  }
  // Lines unknown between the last on the tread and the edge (the depth drops pixels at a jump)
  // may hide the edge anywhere among them: it is taken at the first.
  double last_on_tread = start;
  for (double offset = start - kLineStep; offset >= -(margin + kScanSlack); offset -= kLineStep) {
    verdict = line_at(offset);
    scan.seen = scan.seen || verdict.state != LineState::kUnknown;
    if (is_edge(verdict)) return trim_after(std::max(offset, last_on_tread - kLineStep), verdict);
    if (verdict.state == LineState::kOnPlane) last_on_tread = offset;
    // The tread seen on its plane past the margin: the support reaches that far.
    // (A line up to the threshold's lag past an edge may still read on the plane.)
    if (verdict.state == LineState::kOnPlane && offset <= -(margin + gradual_lag(verdict))) {
      scan.verified = true;
    }
  }
  return scan;
}

}  // namespace foothold_scan
}  // namespace stairnet
