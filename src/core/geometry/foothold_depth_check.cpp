#include "stairnet/geometry/foothold_depth_check.hpp"
#include "stairnet/geometry/robust_statistics.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/depth_pixel.hpp"
#include "stairnet/geometry/depth_tolerance.hpp"

namespace stairnet {

namespace {

// Scan lines (rows across the climb for the front, columns along it for the sides) are this far
// apart; points on a line this far apart, in stretches of at most kSegmentLength (a nosing
// misplaced by a yaw error overruns at one end only).
constexpr double kLineStep = 0.005;
// Lines across the region, for the band the depth sees, this far apart.
constexpr double kBandStep = 0.01;
constexpr double kFrontPointSpacing = 0.01;
constexpr double kSidePointSpacing = 0.005;
constexpr double kSegmentLength = 0.3;
// The interior grid that gives the region's own verdict and the plane's offset in the depth.
constexpr double kInteriorSpacing = 0.02;
// A line is judged off the plane when the median of its residuals exceeds
// kThresholdScale * planeTolerance / sqrt(n) + kThresholdFloor (the median's noise shrinks with
// the number of points; the floor covers a slightly tilted plane fit).
constexpr double kThresholdScale = 1.6;
constexpr double kThresholdFloor = 0.004;
// How far the fitted tread plane may sit from the true one (metres, along its normal). Along a
// ray that meets the plane at a grazing angle this becomes a large depth difference.
constexpr double kPlaneHeightError = 0.005;
// Past a nosing or a side the residual grows at least 0.8 m per metre (the ray meets the riser
// or the ground behind the edge), so a line found off by its threshold may lie up to
// kLagPerResidual * threshold past the edge; the ring reaches kScanSlack beyond the margin, so
// that even at 3 m (a lag of about 4 cm) a tread that goes on past the margin shows it.
constexpr double kLagPerResidual = 1.25;
constexpr double kScanSlack = 0.08;
// A growing residual passes the threshold by at most a line step's growth (under a centimetre)
// plus noise; one this far above it has jumped.
constexpr double kJumpFactor = 2.0;
constexpr double kJumpMargin = 0.02;
// Scans start this far inside the region (at most half its extent).
constexpr double kScanStart = 0.06;
// A line with fewer valid points than this share tells nothing (holes are unknown).
constexpr double kMinValidShare = 0.3;
constexpr int kMinValidPoints = 3;
// The plane's offset in the depth needs this many of the region's points on it.
constexpr std::size_t kMinPlanePoints = 10;
// Rays meeting the tread plane at less than this angle's sine (6 degrees) read nothing of it:
// the plane's own height error alone would be 5 cm of depth there. A camera less than
// kMinViewHeight above the plane sees no tread at all (the tread above it shows its riser).
constexpr double kMinIncidenceSine = 0.1;
constexpr double kMinViewHeight = 0.03;

enum class LineState { kUnknown, kOnPlane, kFarther, kNearer };

struct LineVerdict {
  LineState state = LineState::kUnknown;
  double threshold = 0.0;
  double residual = 0.0;  // the median, metres
};

// Samples a region's tread plane in the depth image, in region coordinates: u along the climb
// from the region's front edge, v sideways from its right (nosing_start side) edge.
class TreadPlaneSampler {
 public:
  TreadPlaneSampler(const FootholdDepthView& view, const Plane& tread_plane,
                    const Foothold& foothold)
      : depth_(*view.depth),
        intrinsics_(view.intrinsics),
        camera_from_frame_(view.frame_from_camera.inverse()),
        plane_(tread_plane),
        plane_in_camera_(tread_plane.transformed(camera_from_frame_)),
        origin_(foothold.region[0]),
        climb_((foothold.region[1] - foothold.region[0]) / foothold.depth),
        lateral_((foothold.region[3] - foothold.region[0]) / foothold.width) {}

  // Measured minus plane depth (metres, camera z) of the pixel that sees the plane at (u, v),
  // and the depth tolerance there: the sensor's (planeTolerance) plus the plane's own error
  // along that ray; false where unknown (behind the camera, outside the image, no depth).
  bool residual(double u, double v, double& residual, double& tolerance) const {
    double plane_z;
    Eigen::Vector3d point = origin_ + u * climb_ + v * lateral_;
    point -= plane_.signedDistance(point) * plane_.normal;
    const Eigen::Vector3d in_camera = camera_from_frame_ * point;
    if (!(in_camera.z() > 0.05)) return false;
    const int col = static_cast<int>(
        std::lround(intrinsics_.fx * in_camera.x() / in_camera.z() + intrinsics_.cx));
    const int row = static_cast<int>(
        std::lround(intrinsics_.fy * in_camera.y() / in_camera.z() + intrinsics_.cy));
    const float measured = depthMetres(depth_, col, row);
    if (!isValidDepth(measured)) return false;
    const Eigen::Vector3d ray((col - intrinsics_.cx) / intrinsics_.fx,
                              (row - intrinsics_.cy) / intrinsics_.fy, 1.0);
    const double incidence = std::abs(plane_in_camera_.normal.dot(ray));
    if (!(incidence >= kMinIncidenceSine * ray.norm())) return false;
    plane_z = plane_in_camera_.rayParameter(Eigen::Vector3d::Zero(), ray);
    if (!(plane_z > 0.0)) return false;
    residual = measured - plane_z;
    tolerance = planeTolerance(plane_z * plane_z) + kPlaneHeightError / incidence;
    return true;
  }

  // The verdict on `count` points from (u, v) in steps of (du, dv), residuals less `offset`.
  LineVerdict line(double u, double v, double du, double dv, int count, double offset) {
    residuals_.clear();
    double tolerance_sum = 0.0;
    for (int i = 0; i < count; ++i) {
      double r, tolerance;
      if (!residual(u + i * du, v + i * dv, r, tolerance)) continue;
      residuals_.push_back(r - offset);
      tolerance_sum += tolerance;
    }
    LineVerdict verdict;
    const int valid = static_cast<int>(residuals_.size());
    if (valid < kMinValidPoints || valid < kMinValidShare * count) return verdict;
    verdict.threshold =
        kThresholdScale * tolerance_sum / valid / std::sqrt(valid) + kThresholdFloor;
    const double middle = upperMedian(residuals_);
    verdict.residual = middle;
    verdict.state = middle > verdict.threshold    ? LineState::kFarther
                    : middle < -verdict.threshold ? LineState::kNearer
                                                  : LineState::kOnPlane;
    return verdict;
  }

 private:
  const cv::Mat& depth_;
  const PinholeIntrinsics& intrinsics_;
  Eigen::Isometry3d camera_from_frame_;
  Plane plane_, plane_in_camera_;
  Eigen::Vector3d origin_, climb_, lateral_;
  std::vector<double> residuals_;
};

// What one scan found: how far to move the edge in (0: the support reaches past the margin, or
// nothing was seen), -1 where no line of the region is on the tread; and whether the depth
// showed the edge or the support past the margin (false: holes, hidden, out of view).
struct EdgeScan {
  double trim = 0.0;
  bool verified = false;
  bool seen = false;  // any line of the scan had depth on it
};

// The lines of one scan: line_at(offset) at `offset` metres inside the region's edge (negative:
// in the ring outside it), up to `extent` (the region's far side).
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
  // The edge lies between the line judged off and the one before it. Where the residual grows
  // with the distance past the edge (a riser behind a nosing), the first line off lies up to
  // the threshold's lag past it; a residual far above the threshold is a jump (a lower tread,
  // the ground beside the flight, a wall), which the lines cannot lag.
  const auto gradual_lag = [](const LineVerdict& line) {
    return kLineStep + kLagPerResidual * line.threshold;
  };
  const auto trim_after = [&](double edge_offset, const LineVerdict& verdict) {
    const bool jump = std::abs(verdict.residual) > kJumpFactor * verdict.threshold + kJumpMargin;
    const double lag = jump ? kLineStep : gradual_lag(verdict);
    scan.trim = std::max(0.0, edge_offset + lag + margin);
    scan.verified = true;
    return scan;
  };
  // A front hidden this far in is unverified; a side that starts on something nearer has
  // spilled onto a wall (or whatever hides the tread there) and moves in like one that starts
  // beyond the tread.
  if (verdict.state == LineState::kNearer && !nearer_is_edge) return scan;
  if (verdict.state == LineState::kFarther || verdict.state == LineState::kNearer) {
    // Already off the tread this far inside: the support begins further in.
    for (double offset = start + kLineStep; offset < extent; offset += kLineStep) {
      const LineVerdict inner = line_at(offset);
      if (inner.state == LineState::kOnPlane) return trim_after(offset - kLineStep, verdict);
      if (inner.state != LineState::kUnknown) verdict = inner;
    }
    scan.trim = -1.0;
    scan.verified = true;
    return scan;
  }
  for (double offset = start - kLineStep; offset >= -(margin + kScanSlack); offset -= kLineStep) {
    verdict = line_at(offset);
    scan.seen = scan.seen || verdict.state != LineState::kUnknown;
    if (is_edge(verdict)) return trim_after(offset, verdict);
    // The tread seen on its plane past the margin: the support reaches that far.
    // (A line up to the threshold's lag past an edge may still read on the plane.)
    if (verdict.state == LineState::kOnPlane && offset <= -(margin + gradual_lag(verdict))) {
      scan.verified = true;
    }
  }
  return scan;
}

// A region nothing could check is withheld, unless it is flagged for a reason already.
void markNotSeen(Foothold& foothold) {
  if (foothold.status == FootholdStatus::kOk || foothold.status == FootholdStatus::kBackEdgeHidden)
    foothold.status = FootholdStatus::kNotSeen;
}

void rebuildRegion(Foothold& foothold, double front, double right, double left,
                   const FootholdParams& params) {
  const Eigen::Vector3d origin = foothold.region[0];
  const Eigen::Vector3d climb = (foothold.region[1] - origin) / foothold.depth;
  const Eigen::Vector3d lateral = (foothold.region[3] - origin) / foothold.width;
  const double depth = foothold.depth - front;
  const double width = foothold.width - right - left;
  if (!(depth > 0.0) || !(width > 0.0)) {
    foothold.has_region = false;
    foothold.status = FootholdStatus::kEmpty;
    foothold.depth = foothold.width = 0.0;
    foothold.centre_start = foothold.centre_end = Eigen::Vector3d::Constant(kNotEstimated);
    return;
  }
  const auto corner = [&](double u, double v) {
    return Eigen::Vector3d(origin + (front + u) * climb + (right + v) * lateral);
  };
  foothold.region = {corner(0.0, 0.0), corner(depth, 0.0), corner(depth, width),
                     corner(0.0, width)};
  foothold.centre_start = corner(0.5 * depth, 0.0);
  foothold.centre_end = corner(0.5 * depth, width);
  foothold.depth = depth;
  foothold.width = width;
  if (depth < params.min_depth) foothold.status = FootholdStatus::kTooShallow;
}

void checkFoothold(const StairEstimate& estimate, const StairStepEstimate& step,
                   const FootholdParams& params, const FootholdDepthView& view,
                   Foothold& foothold) {
  Plane plane;
  if (step.has_tread) {
    plane = step.tread_plane;
  } else {
    plane.normal = estimate.up();
    plane.offset = -plane.normal.dot(foothold.region[0]);
  }
  const double normal_up = plane.normal.dot(estimate.up()) >= 0.0 ? 1.0 : -1.0;
  if (normal_up * plane.signedDistance(view.frame_from_camera.translation()) < kMinViewHeight) {
    markNotSeen(foothold);
    return;
  }
  TreadPlaneSampler sampler(view, plane, foothold);

  // The region's own pixels: their offset from the plane (the fit's bias), and whether most of
  // them see past it (the region is not over this tread at all).
  std::vector<double> on_plane;
  int farther = 0, valid = 0;
  for (double u = 0.5 * kInteriorSpacing; u < foothold.depth; u += kInteriorSpacing) {
    for (double v = 0.5 * kInteriorSpacing; v < foothold.width; v += kInteriorSpacing) {
      double r, tolerance;
      if (!sampler.residual(u, v, r, tolerance)) continue;
      ++valid;
      if (r > tolerance) ++farther;
      if (std::abs(r) <= tolerance) on_plane.push_back(r);
    }
  }
  if (valid > 0 && farther > static_cast<int>(on_plane.size()) && 2 * farther >= valid) {
    foothold.status = FootholdStatus::kNoDepthSupport;
    return;
  }
  // A tread seen at a grazing angle reads no depth, one above the camera only nearer surfaces:
  // no offset to take out, and the scans' starting lines tell whether they can judge.
  const bool seen =
      on_plane.size() >= kMinPlanePoints && 2 * on_plane.size() >= static_cast<std::size_t>(valid);
  const double offset = seen ? upperMedian(on_plane) : 0.0;

  // The band of the region the depth sees on its plane: the rows across it where a stretch of
  // the line lies on the plane (a descending flight hides each tread's part behind the step
  // above, where everything is nearer; a region cut by the image border is seen in part).
  const double depth = foothold.depth, width = foothold.width;
  const int segments = std::max(1, static_cast<int>(std::lround(width / kSegmentLength)));
  const double segment = width / segments;
  const int segment_points = std::max(2, static_cast<int>(segment / kFrontPointSpacing) + 1);
  const double segment_spacing = segment / (segment_points - 1);
  double band_start = depth, band_end = -1.0;
  for (double u = kBandStep / 2; u < depth; u += kBandStep) {
    for (int s = 0; s < segments; ++s) {
      const LineVerdict verdict =
          sampler.line(u, s * segment, 0.0, segment_spacing, segment_points, offset);
      if (verdict.state != LineState::kOnPlane) continue;
      band_start = std::min(band_start, u);
      band_end = std::max(band_end, u);
      break;
    }
  }
  const bool band = band_end >= band_start;
  // No line across the region lies on its plane: the depth does not see this tread (above the
  // camera, at a grazing angle, in a hole). Its region is extrapolated from the risers and the
  // lattice, with no edge the depth could check: withheld.
  if (!band) {
    markNotSeen(foothold);
    return;
  }

  // The sides, along the seen band: an open side sees the ground beyond, a wall is nearer.
  double right = 0.0, left = 0.0;
  bool sides_checked = true;
  {
    const double band_depth = band_end - band_start;
    const int side_points = std::max(2, static_cast<int>(band_depth / kSidePointSpacing) + 1);
    const double side_spacing = band_depth / (side_points - 1);
    const double side_start = std::min(kScanStart, 0.5 * width);
    // Where the view ends (the image border) the region stops, inset by the margin: no edge
    // there to check.
    const auto side_trim = [&](bool right_side, bool at_border) {
      const EdgeScan scan = edgeTrim(
          [&](double inside) {
            const double v = right_side ? inside : width - inside;
            return sampler.line(band_start, v, side_spacing, 0.0, side_points, offset);
          },
          side_start, width, params.side_margin, true);
      sides_checked = sides_checked && (scan.verified || at_border);
      return scan.trim < 0.0 ? width : scan.trim;
    };
    right = side_trim(true, step.start_side_at_border);
    left = side_trim(false, step.end_side_at_border);
  }
  // Then the front, between the sides as moved in, in stretches along the nosing; the trim is
  // the worst stretch's. A stretch out of view tells nothing, nor does one wholly off the tread;
  // one seen whose edge the depth does not show leaves the front unchecked.
  double front = 0.0;
  bool front_checked = false, front_unchecked = false;
  const double front_width = width - right - left;
  const int front_segments =
      std::max(1, static_cast<int>(std::lround(front_width / kSegmentLength)));
  const double front_segment = front_width / front_segments;
  const int front_points = std::max(2, static_cast<int>(front_segment / kFrontPointSpacing) + 1);
  const double front_spacing = front_segment / (front_points - 1);
  for (int s = 0; s < front_segments && front_width > 0.0; ++s) {
    const double v0 = right + s * front_segment;
    const EdgeScan scan = edgeTrim(
        [&](double u) { return sampler.line(u, v0, 0.0, front_spacing, front_points, offset); },
        band_start, depth, params.front_margin, false);
    if (scan.trim < 0.0) continue;
    front = std::max(front, scan.trim);
    front_checked = front_checked || scan.verified;
    front_unchecked = front_unchecked || (scan.seen && !scan.verified);
  }

  if (front > 0.0 || right > 0.0 || left > 0.0) rebuildRegion(foothold, front, right, left, params);
  // A region is usable only where the depth showed its front and its sides (or the view ends).
  if (foothold.has_region && (!front_checked || front_unchecked || !sides_checked))
    markNotSeen(foothold);
}

}  // namespace

bool FootholdDepthView::usable() const {
  return depth && !depth->empty() && (depth->type() == CV_16UC1 || depth->type() == CV_32FC1) &&
         intrinsics.valid() && depth->size() == intrinsics.size();
}

void checkFootholdsAgainstDepth(const StairEstimate& estimate, const FootholdParams& params,
                                const FootholdDepthView& view, std::vector<Foothold>& footholds) {
  if (!view.usable()) return;
  const std::size_t count = std::min(footholds.size(), estimate.steps.size());
  for (std::size_t i = 0; i < count; ++i) {
    if (!footholds[i].has_region) continue;
    checkFoothold(estimate, estimate.steps[i], params, view, footholds[i]);
  }
}

}  // namespace stairnet
