#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "stairnet/stair_line.hpp"

namespace stairnet {

// Line linking (paper §3.3), all distances in network-input pixels.
struct LinkerParams {
  // 1. Keep cells above this confidence (the Gaussian labels make these the cells near the
  //    line endpoints).
  float confidence_threshold = 0.75f;
  // 2. ... at most this many, highest confidence first.
  int max_cells = 50;
  // 3. 8-connected groups smaller than this are dropped (single cells by default). Checked
  //    after the merge step, so that a lone confident end cell of a short line that continues
  //    another group's line still joins it; a lone cell that continues nothing is dropped.
  int min_group_cells = 2;
  // 5. Two groups merge when their left endpoints or their right endpoints are this close
  //    (and, so that the aligned ends of neighbouring parallel edges stay apart, no more than
  //    line_merge_distance apart vertically) ...
  float endpoint_merge_distance = 16.0f;
  // ... or when their fitted lines meet inside [0, input_size] and pass within this vertical
  //    distance of each other at both groups (this also catches exactly parallel fits of one
  //    line, which have no intersection).
  float line_merge_distance = 6.0f;
  // 2. (grouping) Two 8-neighbour cells join one group only when their segments come within
  //    this distance of each other. Pieces of one line touch (distance ~0); the cells of two
  //    parallel edges 12-16 px apart are often grid neighbours too (slanted lines cross rows),
  //    and without this test they would be fitted as one line.
  float cell_join_distance = 6.0f;
};

// Groups, fits (least squares y = kx + b over the cells' segment endpoints), merges and refits.
// Holds scratch buffers so that repeated calls do not allocate once warmed up.
class LineLinker {
 public:
  explicit LineLinker(LinkerParams params = {});

  const LinkerParams& params() const { return params_; }
  void setParams(const LinkerParams& params) { params_ = params; }

  // cells: one line type, network-input pixels. Appends the linked lines to `lines`, their
  // endpoints clipped to `image_region` (network-input pixels: the camera image's part of the
  // input, the rest is letterbox padding). A fit may otherwise run past the image's border, and
  // a line with no part inside it is dropped.
  void link(const std::vector<CellSegment>& cells, int input_size, const cv::Rect2f& image_region,
            std::vector<StairLine>& lines);
  // The same, clipped to the whole input square.
  void link(const std::vector<CellSegment>& cells, int input_size, std::vector<StairLine>& lines);

 private:
  // Least-squares sums and extent of one group; merging two groups adds their sums, so the
  // refit after a merge is exact without revisiting the cells.
  struct GroupFit {
    double n = 0.0, sum_x = 0.0, sum_y = 0.0, sum_xx = 0.0, sum_xy = 0.0;
    double min_x = 0.0, max_x = 0.0;
    double confidence_sum = 0.0;
    int cell_count = 0;
    double slope = 0.0, intercept = 0.0;
    bool alive = true;
  };

  LinkerParams params_;
  std::vector<GroupFit> fits_;
  std::vector<int> order_;
  std::vector<int> group_of_cell_;
  std::vector<std::vector<int>> groups_;
};

}  // namespace stairnet
