#include "segmentation_pass.hpp"

#include <algorithm>

#include "stairnet/geometry/depth_tolerance.hpp"

namespace stairnet {
namespace stair_passes {
namespace {

void segmentTreads(const StairModelParams& params, const FrameGeometry& frame, double tilt_deg,
                   bool constrain_normals, const std::vector<ImageLine>& split_lines,
                   SurfaceLayer& treads, std::vector<SurfaceFragment>& fragments) {
  treads.segmenter.segment(treads.points, kTread, frame.image_size, frame.stride, frame.up,
                           segmentationParams(params, frame, kTread, tilt_deg, constrain_normals),
                           fragments, nullptr, &split_lines);
}

// Without gravity the treads' mean normal is up. Two passes: the hint's tilt can merge or
// split treads in the first segmentation.
void estimateUpFromTreads(const StairModelParams& params, const std::vector<ImageLine>& split_lines,
                          FrameGeometry& frame, SurfaceLayer& treads,
                          std::vector<SurfaceFragment>& fragments) {
  for (int pass = 0; pass < 2; ++pass) {
    segmentTreads(params, frame, pass == 0 ? 40.0 : 2.0 * params.max_tread_tilt_deg, false,
                  split_lines, treads, fragments);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const SurfaceFragment& f : fragments) {
      const Eigen::Vector3d& n = f.fit.plane.normal;
      sum += (n.dot(frame.up) >= 0.0 ? 1.0 : -1.0) * f.fit.inlier_count * n;
    }
    if (sum.norm() < 1e-9) break;
    frame.up = sum.normalized();
  }
}

}  // namespace

SegmentationParams segmentationParams(const StairModelParams& params, const FrameGeometry& frame,
                                      SurfaceClass surface, double tilt_deg,
                                      bool constrain_normals) {
  SegmentationParams seg;
  seg.min_points = std::max(10, params.min_surface_pixels / (frame.stride * frame.stride));
  seg.max_gap = surface == kTread ? params.tread_max_gap : params.riser_max_gap;
  if (surface == kRiser) {
    // A riser's holes are bridged only where the depth either side agrees: at a nosing the
    // sensor drops out too, and the riser beyond lies a run farther.
    seg.bridge_depth_step.tolerance = kPlaneDistance;
    seg.bridge_depth_step.tolerance_per_m2 = kPlaneDistancePerM2;
  }
  seg.min_separation = 0.5 * (surface == kTread ? params.min_rise : params.min_run);
  seg.max_tilt_rad = tilt_deg * kDegree;
  seg.min_inlier_ratio = params.min_inlier_ratio;
  seg.plane_fit = params.plane_fit;
  seg.constrain_normals = constrain_normals;
  seg.camera_centre = frame.camera_centre;
  return seg;
}

void segmentSurfaces(const StairModelParams& params, bool gravity_aligned,
                     const std::vector<ImageLine>& split_lines, FrameGeometry& frame,
                     SurfaceLayer& treads, SurfaceLayer& risers,
                     std::vector<SurfaceFragment>& tread_fragments,
                     std::vector<SurfaceFragment>& riser_fragments) {
  if (!gravity_aligned) estimateUpFromTreads(params, split_lines, frame, treads, tread_fragments);
  segmentTreads(params, frame, params.max_tread_tilt_deg, params.constrain_normals, split_lines,
                treads, tread_fragments);
  // Risers above the camera touch in the image (their treads are hidden): split them along
  // the flight's axis, from the largest risers' planes.
  const SegmentationParams riser_params = segmentationParams(
      params, frame, kRiser, params.max_riser_tilt_deg, params.constrain_normals);
  risers.segmenter.labelComponents(risers.points, frame.image_size, frame.stride,
                                   riser_params.max_gap, riser_params.bridge_depth_step);
  Eigen::Vector3d riser_axis;
  const bool have_riser_axis =
      risers.segmenter.dominantNormal(risers.points, kRiser, frame.up, riser_params, 3, riser_axis);
  risers.segmenter.resplit(risers.points, kRiser, frame.up, riser_params,
                           have_riser_axis ? &riser_axis : nullptr, riser_fragments, &split_lines);
}

}  // namespace stair_passes
}  // namespace stairnet
