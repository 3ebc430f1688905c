#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/surface_segmentation.hpp"

namespace stairnet {

struct OrientationRelabelParams {
  // The surface's direction at a pixel: the chord between the depth points this many pixels
  // above and below it (each the mean of three columns).
  int row_offset = 4;
  // Pixels are judged on a grid of this spacing (a power of two; others round down); every
  // point takes its grid cell's verdict.
  int grid = 4;
  // A chord this close to horizontal (|cos| to up) votes tread; one this close to vertical votes
  // riser when the surface also faces the camera (|cos| of its normal, from the chord and the
  // one across, to the ray).
  float tread_max_vertical = 0.42f;
  float riser_min_vertical = 0.87f;
  float riser_min_facing = 0.5f;
  // Votes are pooled over a window of grid cells, wide and low (stair surfaces are wide strips
  // in the image): a point changes class when at least min_decided of the window's cells voted
  // and min_vote of those votes (net) are for the other class.
  int window_cells_wide = 4;
  int window_cells_high = 3;
  float min_decided = 0.3f;
  float min_vote = 0.6f;
  // A class changes only when at least this share of its points would: a few contradicting
  // points are noise and edges, the network's gross errors (a flight labelled riser, the
  // treads of a dark flight labelled riser) contradict it on a large share.
  float min_moved_share = 0.05f;
  // A sparse pass (every 8th grid cell each way) goes first: the full votes are cast only where
  // at least this share of its samples of one class votes for the other. Raw votes disagree more
  // than pooled ones, so this lies above min_moved_share.
  float sparse_min_against = 0.10f;
};

// Moves points between the tread and riser sets where the depth clearly shows the other
// surface's orientation: the network at times labels a whole flight riser, but the depth
// still tells a horizontal surface from a vertical one. A pixel votes only where its depth is
// straight across both neighbours (no edge or depth jump in between). Both sets stay in raster
// order. Buffers are kept between frames.
class OrientationRelabeler {
 public:
  explicit OrientationRelabeler(OrientationRelabelParams params = {}) : params_(params) {}
  void setParams(const OrientationRelabelParams& params) { params_ = params; }
  const OrientationRelabelParams& params() const { return params_; }

  // depth: CV_16UC1 mm or CV_32FC1 m with `intrinsics` (other types: nothing moves); the sets'
  // points are in the target frame, up a unit vector there.
  void relabel(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
               const Eigen::Isometry3d& target_from_camera, const Eigen::Vector3d& up,
               SurfacePoints& treads, SurfacePoints& risers);

  // Points moved in the last call.
  int movedToRiser() const { return moved_to_riser_; }
  int movedToTread() const { return moved_to_tread_; }

 private:
  // Fills votes_ and decided_; false (nothing voted) when a sparse sample of the votes already
  // shows that neither class would move.
  template <typename DepthT>
  bool vote(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
            const Eigen::Isometry3d& target_from_camera, const Eigen::Vector3d& up,
            SurfacePoints* const sets[2]);

  OrientationRelabelParams params_;
  cv::Mat votes_;    // per grid cell: +1 horizontal, -1 vertical, 0 none; then pooled
  cv::Mat decided_;  // per grid cell: 1 where it voted; then pooled
  cv::Mat verdict_;  // per grid cell: the SurfaceClass its points take (kBackground: keep)
  std::vector<std::uint8_t> move_[2];
  SurfacePoints merged_[2];
  int moved_to_riser_ = 0;
  int moved_to_tread_ = 0;
};

}  // namespace stairnet
