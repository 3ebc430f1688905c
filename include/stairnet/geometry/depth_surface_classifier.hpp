#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/geometry/depth_chord_row.hpp"
#include "stairnet/geometry/depth_chords.hpp"
#include "stairnet/geometry/sparse_depth_fill.hpp"
#include "stairnet/geometry/wall_vote_filter.hpp"

namespace stairnet {

struct DepthSurfaceParams {
  // Pixels are judged on a grid of this spacing (a power of two; others round down): each
  // cell's centre casts one chord vote (depth_chords.hpp), and every pixel takes its cell's
  // pooled verdict.
  int grid = 4;
  // The chords span this many pixels either side of a cell's centre up to reference_depth, and
  // proportionally more beyond it (at most max_row_offset): the depth noise grows with z^2, a
  // chord's length in metres only with z, so far chords must span more pixels to keep their
  // angle error down.
  int row_offset = 4;
  int max_row_offset = 6;
  float reference_depth = 1.5f;
  // The chords' end points average this many pixels either side in their row up to
  // reference_depth, proportionally more beyond it (at most max_half_width): stair surfaces are
  // wide, and averaging along them cuts the noise where it is largest.
  int half_width = 1;
  int max_half_width = 4;
  // A chord whose centre leaves it by up to this many metres per square metre of range still
  // votes, however short it is: about three sigma of the depth noise of its points (the
  // D435's sigma is about 0.002 z^2), which would otherwise make most short riser chords look
  // bent at an edge.
  float bend_noise_per_m2 = 0.006f;
  // Treads also need a level normal (within about 25 degrees): the relabeler's one chord
  // takes a side wall seen along its length for a floor.
  ChordVoteThresholds thresholds{0.42f, 0.87f, 0.5f, 0.9f};
  // Votes are pooled over a window of cells, wide and low (stair surfaces are wide strips in the
  // image): a cell is tread (riser) where at least min_decided of the window's cells voted and
  // min_vote of those votes (net) are horizontal (vertical). Edges, holes and oblique or
  // sideways surfaces stay "other".
  int window_cells_wide = 4;
  int window_cells_high = 3;
  float min_decided = 0.3f;
  float min_vote = 0.6f;
  // Vertical surfaces taller than a step are walls, not risers (WallVoteFilter).
  WallVoteFilterParams walls;
  // The chords are cast on the depth with its specks' holes filled (dark and shiny surfaces).
  SparseDepthFillParams sparse_fill;
};

// Labels each pixel of an aligned depth image tread-like (horizontal), riser-like (vertical and
// facing the camera) or other (kBackground: no depth, an edge, an oblique or sideways surface),
// from the depth, its intrinsics and gravity alone, over the whole image: the network's masks
// are not needed. Works at the depth image's own resolution. Buffers are kept between frames.
class DepthSurfaceClassifier {
 public:
  explicit DepthSurfaceClassifier(DepthSurfaceParams params = {})
      : params_(params), wall_filter_(params.walls), sparse_filler_(params.sparse_fill) {}
  void setParams(const DepthSurfaceParams& params) {
    params_ = params;
    wall_filter_.setParams(params.walls);
    sparse_filler_ = SparseDepthFiller(params.sparse_fill);
  }
  const DepthSurfaceParams& params() const { return params_; }

  // depth: CV_16UC1 mm or CV_32FC1 m with `intrinsics`; up_camera: the up direction in the
  // depth camera's optical frame (any length but zero). `labels` becomes CV_8UC1 of the depth's
  // size with SurfaceClass values. False (labels all kBackground, failureReason() says why) when
  // the depth is empty or of another type, has no valid pixel, or up is unknown (zero or NaN).
  bool classify(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
                const Eigen::Vector3d& up_camera, cv::Mat& labels);

  // Why the last classify() returned false; empty after a success.
  const std::string& failureReason() const { return failure_; }
  // The last call's pixel counts per class.
  int treadPixels() const { return tread_pixels_; }
  int riserPixels() const { return riser_pixels_; }
  // The depth the last call labelled: its input, or a copy with the specks' holes filled
  // (SparseDepthFiller). Valid until the next call and while the input lives; the labels' clouds
  // take their points from it.
  const cv::Mat& labelledDepth() const { return labelled_depth_; }

 private:
  template <typename DepthT>
  int vote(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
           const Eigen::Vector3f& up_camera);
  template <typename DepthT>
  void spread(const cv::Mat& depth, cv::Mat& labels);
  bool fail(const char* reason, cv::Mat& labels);

  DepthSurfaceParams params_;
  cv::Mat votes_;    // per cell: +1 horizontal, -1 vertical, 0 none; then pooled
  cv::Mat decided_;  // per cell: 1 where it voted; then pooled
  cv::Mat verdict_;  // per cell: the SurfaceClass its pixels take
  cv::Mat points_;   // per cell: its centre's point (CV_32FC3; NaN without depth)
  cv::Mat normals_;  // per riser cell: its horizontal normal (CV_32FC3)
  std::vector<std::uint8_t> cell_row_labels_;  // one cell row's verdicts, one per pixel column
  DepthChordRow chord_row_;                    // one cell row's chords and their verdicts
  std::vector<int> chord_offsets_;             // one cell row's chord lengths (pixels)
  WallVoteFilter wall_filter_;
  SparseDepthFiller sparse_filler_;
  cv::Mat filled_depth_;    // the depth with its specks' holes filled, where there were any
  cv::Mat labelled_depth_;  // a header of the input or of filled_depth_
  std::string failure_;
  int tread_pixels_ = 0;
  int riser_pixels_ = 0;
};

}  // namespace stairnet
