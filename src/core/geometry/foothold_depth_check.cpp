#include "stairnet/geometry/foothold_depth_check.hpp"
#include "stairnet/geometry/edge_uncertainty.hpp"
#include "stairnet/geometry/robust_statistics.hpp"
#include "tread_line_scan.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace stairnet {

namespace {

using foothold_scan::EdgeScan;
using foothold_scan::edgeTrim;
using foothold_scan::kScanSlack;
using foothold_scan::kScanStart;
using foothold_scan::LineState;
using foothold_scan::LineVerdict;
using foothold_scan::TreadPlaneSampler;

// Points on a line this far apart, in stretches of at most kSegmentLength (a nosing misplaced
// by a yaw error overruns at one end only).
constexpr double kFrontPointSpacing = 0.01;
constexpr double kSidePointSpacing = 0.005;
constexpr double kSegmentLength = 0.3;
// A front or back at least this wide is scanned in two stretches or more: one stretch finds
// the edge at its middle only, and an edge turned against the region (a direction off by
// degrees, which no riser measured) lies further in at one of its ends.
constexpr double kMinTwoStretchWidth = 0.1;
// Lines across the region, for the band the depth sees, this far apart.
constexpr double kBandStep = 0.01;
// The interior grid that gives the region's own verdict and the plane's offset in the depth.
constexpr double kInteriorSpacing = 0.02;
// The plane's offset in the depth needs this many of the region's points on it.
constexpr std::size_t kMinPlanePoints = 10;
// A tracked region is in view when one of its points this far apart projects into the image.
constexpr double kViewProbeSpacing = 0.05;
// A camera less than kMinViewHeight above the plane sees no tread at all (the tread above it
// shows its riser).
constexpr double kMinViewHeight = 0.03;

// A region nothing could check is withheld, unless it is flagged for a reason already.
void markNotSeen(Foothold& foothold) {
  if (foothold.status == FootholdStatus::kOk || foothold.status == FootholdStatus::kBackEdgeHidden)
    foothold.status = FootholdStatus::kNotSeen;
}

void rebuildRegion(Foothold& foothold, double front, double back, double right, double left,
                   const FootholdParams& params) {
  const Eigen::Vector3d origin = foothold.region[0];
  const Eigen::Vector3d climb = (foothold.region[1] - origin) / foothold.depth;
  const Eigen::Vector3d lateral = (foothold.region[3] - origin) / foothold.width;
  const double depth = foothold.depth - front - back;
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
  if (depth < params.min_depth || width < params.min_depth)
    foothold.status = FootholdStatus::kTooShallow;
}

// A region of the tracked stair is checked only where this frame sees it, and a side whose ring
// leaves the image counts as at the border (the tracker knows no border).
bool inView(const TreadPlaneSampler& sampler, const Foothold& foothold) {
  for (double u = 0.0; u <= foothold.depth; u += kViewProbeSpacing) {
    for (double v = 0.0; v <= foothold.width; v += kViewProbeSpacing) {
      if (sampler.inImage(u, v)) return true;
    }
  }
  return false;
}

// Each stretch of a front or back finds its edge where the stretch's middle crosses it (the
// median of its line turns there), so an edge turned against the region lies further in at one
// end of each stretch. A straight line through the stretches' found edges (trim by position
// along the edge) gives the trim at the region's two ends: the larger, or -inf with fewer than
// two stretches that found the edge.
double trimAtEnds(const std::vector<Eigen::Vector2d>& found, double v_start, double v_end) {
  if (found.size() < 2) return -INFINITY;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& f : found) mean += f / static_cast<double>(found.size());
  double vv = 0.0, vt = 0.0;
  for (const Eigen::Vector2d& f : found) {
    vv += (f.x() - mean.x()) * (f.x() - mean.x());
    vt += (f.x() - mean.x()) * (f.y() - mean.y());
  }
  if (!(vv > 0.0)) return -INFINITY;
  const double slope = vt / vv;
  return mean.y() + slope * ((slope > 0.0 ? v_end : v_start) - mean.x());
}

void checkFoothold(const StairEstimate& estimate, const StairStepEstimate& step,
                   const FootholdParams& params, const FootholdDepthView& view, bool tracked,
                   double yaw_rad, Foothold& foothold) {
  Plane plane;
  if (step.has_tread) {
    plane = step.tread_plane;
  } else {
    plane.normal = estimate.up();
    plane.offset = -plane.normal.dot(foothold.region[0]);
  }
  TreadPlaneSampler sampler(*view.depth, view.intrinsics, view.frame_from_camera, plane, foothold);
  bool start_at_border = step.start_side_at_border, end_at_border = step.end_side_at_border;
  if (tracked) {
    if (!inView(sampler, foothold)) return;
    const double ring = params.side_margin + kScanSlack, middle = 0.5 * foothold.depth;
    start_at_border = !sampler.inImage(middle, -ring);
    end_at_border = !sampler.inImage(middle, foothold.width + ring);
  }
  const double normal_up = plane.normal.dot(estimate.up()) >= 0.0 ? 1.0 : -1.0;
  if (normal_up * plane.signedDistance(view.frame_from_camera.translation()) < kMinViewHeight) {
    markNotSeen(foothold);
    return;
  }

  // The region's own pixels: their offset from the plane (the fit's bias), and whether most of
  // them see past it (the region is not over this tread at all).
  std::vector<double> on_plane, scaled;
  int farther = 0, valid = 0;
  for (double u = 0.5 * kInteriorSpacing; u < foothold.depth; u += kInteriorSpacing) {
    for (double v = 0.5 * kInteriorSpacing; v < foothold.width; v += kInteriorSpacing) {
      double r, tolerance, z;
      if (!sampler.residual(u, v, r, tolerance, nullptr, 0.0, &z)) continue;
      ++valid;
      if (r > tolerance) ++farther;
      if (std::abs(r) > tolerance) continue;
      on_plane.push_back(r);
      scaled.push_back(r / (z * z));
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
  if (seen) sampler.setNoisePerSquareMetre(madSigma(scaled));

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
    // A side scan finds the side where the band's middle crosses it; a direction turned by the
    // flight's yaw uncertainty moves the side across at the region's ends, which no scan sees.
    const double band_middle = 0.5 * (band_start + band_end);
    const double side_margin = params.side_margin + params.sigma_k * finiteOr(yaw_rad, 0.0) *
                                                        std::max(band_middle, depth - band_middle);
    // Where the view ends (the image border) the region stops, inset by the margin: no edge
    // there to check. A side said to be at the border whose ring the image shows is not (the
    // estimate's side lies inside the view: the depth must show it); one whose region runs out
    // of the image (a nosing drawn past the view) stops where the view does.
    const double ring = params.side_margin + kScanSlack;
    const auto side_trim = [&](bool right_side, bool at_border) {
      const auto v_of = [&](double inside) { return right_side ? inside : width - inside; };
      if (at_border && sampler.inImage(band_middle, v_of(-ring))) at_border = false;
      double out_of_view = 0.0;
      if (at_border) {
        while (out_of_view < 0.5 * width && !sampler.inImage(band_middle, v_of(out_of_view)))
          out_of_view += foothold_scan::kLineStep;
      }
      const EdgeScan scan = edgeTrim(
          [&](double inside) {
            return sampler.line(band_start, v_of(inside), side_spacing, 0.0, side_points, offset,
                                right_side ? 1.0 : -1.0);
          },
          side_start, width, side_margin, true);
      sides_checked = sides_checked && (scan.verified || at_border);
      if (scan.trim < 0.0) return width;
      return out_of_view > 0.0 ? std::max(scan.trim, out_of_view + side_margin) : scan.trim;
    };
    right = side_trim(true, start_at_border);
    left = side_trim(false, end_at_border);
  }
  // Then the front, between the sides as moved in, in stretches along the nosing; the trim is
  // the worst stretch's. A stretch out of view tells nothing, nor does one wholly off the tread;
  // one seen whose edge the depth does not show leaves the front unchecked.
  double front = 0.0;
  bool front_checked = false, front_unchecked = false;
  std::vector<Eigen::Vector2d> front_edges, back_edges;
  const double front_width = width - right - left;
  const int front_segments = std::max(front_width >= kMinTwoStretchWidth ? 2 : 1,
                                      static_cast<int>(std::lround(front_width / kSegmentLength)));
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
    if (std::isfinite(scan.edge_trim))
      front_edges.emplace_back(v0 + 0.5 * front_segment, scan.edge_trim);
    front_checked = front_checked || scan.verified;
    front_unchecked = front_unchecked || (scan.seen && !scan.verified);
  }

  // The back, where the camera faces the next riser (a descending flight's tread hides its
  // back behind the step above, which no depth can check). Only where the depth shows the riser
  // (or a drop) does the back move in: a back edge not seen keeps the lattice's, and the lag of
  // a riser not met would cost most treads centimetres.
  double back = 0.0;
  const Eigen::Vector3d climb = (foothold.region[1] - foothold.region[0]) / depth;
  const bool faces_riser =
      climb.dot(foothold.region[1] - view.frame_from_camera.translation()) > 0.0;
  for (int s = 0; s < front_segments && front_width > 0.0 && faces_riser; ++s) {
    const double v0 = right + s * front_segment;
    const EdgeScan scan = edgeTrim(
        [&](double inside) {
          return sampler.line(depth - inside, v0, 0.0, front_spacing, front_points, offset, -1.0);
        },
        std::min(kScanStart, 0.5 * depth), depth, params.back_margin, true);
    if (scan.verified && scan.trim > 0.0) back = std::max(back, scan.trim);
    if (scan.verified && std::isfinite(scan.edge_trim))
      back_edges.emplace_back(v0 + 0.5 * front_segment, scan.edge_trim);
  }
  front = std::max(front, trimAtEnds(front_edges, right, right + front_width));
  if (front > 0.0) {
    // The region's front lies the nosing's k sigmas behind the nosing plus the margin.
    const double inset = climb.dot(foothold.region[0] - step.nosing_start) - params.front_margin;
    front += std::max(0.0, front + inset - kFootholdFrontAgreement);
  }
  back = std::max(back, trimAtEnds(back_edges, right, right + front_width));

  if (front > 0.0 || back > 0.0 || right > 0.0 || left > 0.0)
    rebuildRegion(foothold, front, back, right, left, params);
  // A region is usable only where the depth showed its front and its sides (or the view ends).
  if (foothold.has_region && (!front_checked || front_unchecked || !sides_checked))
    markNotSeen(foothold);
}

void checkEach(const StairEstimate& estimate, const FootholdParams& params,
               const FootholdDepthView& view, bool tracked, std::vector<Foothold>& footholds) {
  if (!view.usable()) return;
  const std::size_t count = std::min(footholds.size(), estimate.steps.size());
  std::vector<EdgeUncertainty> sigmas;
  edgeUncertainties(estimate, sigmas);
  for (std::size_t i = 0; i < count; ++i) {
    if (!footholds[i].has_region) continue;
    checkFoothold(estimate, estimate.steps[i], params, view, tracked, sigmas[i].yaw_rad,
                  footholds[i]);
  }
}

}  // namespace

bool FootholdDepthView::usable() const {
  return depth && !depth->empty() && (depth->type() == CV_16UC1 || depth->type() == CV_32FC1) &&
         intrinsics.valid() && depth->size() == intrinsics.size();
}

void checkFootholdsAgainstDepth(const StairEstimate& estimate, const FootholdParams& params,
                                const FootholdDepthView& view, std::vector<Foothold>& footholds) {
  checkEach(estimate, params, view, false, footholds);
}

void checkTrackedFootholdsAgainstDepth(const StairEstimate& tracked, const FootholdParams& params,
                                       const FootholdDepthView& view,
                                       std::vector<Foothold>& footholds) {
  checkEach(tracked, params, view, true, footholds);
}

}  // namespace stairnet
