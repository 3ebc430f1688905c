#pragma once

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/footholds.hpp"
#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet {

// The aligned depth image a stair estimate was made from, and where its camera is.
struct FootholdDepthView {
  const cv::Mat* depth = nullptr;  // CV_16UC1 millimetres (0 = none) or CV_32FC1 metres
  PinholeIntrinsics intrinsics;    // of the depth image
  // Maps camera (optical frame) points into the estimate's frame.
  Eigen::Isometry3d frame_from_camera = Eigen::Isometry3d::Identity();

  // A non-empty depth image of a supported type and the intrinsics' size.
  bool usable() const;
};

// Where the depth puts a region's front (its edge, the scan's lag and the margin) at most this
// far (metres) behind the estimate's nosing plus the margin, the two agree: the lag and the
// nosing's sigmas (ground-truth masks at 0.5-3 m: about 2 cm at most). Further behind, the
// masks placed the nosing centimetres wrong, and the tread plane fitted to the same masks, on
// which the scan reads the edge and sizes its lag, is as suspect (on the demo model such fronts
// still overran the true nosing by up to 1 cm): the front moves in by the excess once more.
constexpr double kFootholdFrontAgreement = 0.02;

// Checks each foothold region (computeFootholds) against the measured depth, which the masks
// do not bias. Where a ray meets the tread plane inside the region or in a ring around it as
// wide as the margin (plus the detection's own slack), the measured depth should lie on that
// plane. Clearly farther means the ray passes the nosing or an open side (no tread there);
// nearer inside the side ring means a wall. The region's front and sides are moved in to where
// the support ends, plus the margin (a front that the depth puts further behind the nosing than
// kFootholdFrontAgreement moves in by the excess again); a region whose own pixels mostly lie
// beyond its plane is withheld (FootholdStatus::kNoDepthSupport). A region stays usable only where
// the depth showed its front and each side that is not at the image border: the edge itself, or the
// tread on its plane past the margin (by more than a line's lag). Otherwise it keeps its geometry
// and is flagged kNotSeen: a tread above the camera or seen at a grazing angle, a front hidden by
// an object, an edge lost in holes. Regions shrunk below min_depth are flagged too shallow, those
// with nothing left empty.
void checkFootholdsAgainstDepth(const StairEstimate& estimate, const FootholdParams& params,
                                const FootholdDepthView& view, std::vector<Foothold>& footholds);

// The same check for the footholds of a tracked stair (the tracker's, in the fixed frame: the
// view's frame_from_camera maps into it) against the current frame's depth. A region wholly out
// of this frame's view keeps what the tracker knows (steps behind or under the robot); one in
// view is trimmed and flagged as above, a side whose ring leaves the image counting as at the
// border.
void checkTrackedFootholdsAgainstDepth(const StairEstimate& tracked, const FootholdParams& params,
                                       const FootholdDepthView& view,
                                       std::vector<Foothold>& footholds);

}  // namespace stairnet
