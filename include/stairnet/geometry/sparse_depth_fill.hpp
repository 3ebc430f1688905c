#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace stairnet {

struct SparseDepthFillParams {
  // A pixel without depth in a speckled stretch takes the mean of the pixels with depth in its
  // window of (2 radius + 1)^2 pixels.
  int radius = 2;
  // Speckled: a cell of 4 x 4 pixels whose 3 x 3 cells around it hold some depth but less than
  // this share of their pixels, with depth in two of the three cells on each of its four sides. A
  // big hole's border has depth on one side only, and an edge's lost pixels (the sensor drops a
  // pixel or two along every depth jump) leave most of the block with depth: both stay holes.
  float max_valid_share = 0.5f;
  // A hole is filled only where its window's depths agree: their standard deviation at most
  // this many metres plus this many per square metre of range (about the depth noise).
  float max_spread = 0.01f;
  float max_spread_per_m2 = 0.003f;
};

// Dark and shiny surfaces return depth only in specks (a dark stair keeps about one pixel in
// six or seven): too few for a chord's end points, which need depth within a pixel of where
// they fall (depth_chords.hpp). Filling the specks' holes with their neighbours' mean gives the
// chords their ends again; dense depth and big holes are left as they are. Buffers are kept
// between frames.
class SparseDepthFiller {
 public:
  explicit SparseDepthFiller(SparseDepthFillParams params = {}) : params_(params) {}

  // `depth`: CV_16UC1 millimetres or CV_32FC1 metres. Returns how many pixels were filled; when
  // any were, `filled` is a copy of `depth` (same type) with them filled, else it is untouched.
  // Other types and an empty image fill nothing.
  int fill(const cv::Mat& depth, cv::Mat& filled);

 private:
  template <typename DepthT>
  int fillTyped(const cv::Mat& depth, cv::Mat& filled);
  // Marks speckled_ cells from cell_counts_; false where there is none.
  bool markSpeckledCells(int cell_rows, int cell_cols, int image_rows, int image_cols);

  SparseDepthFillParams params_;
  std::vector<int> cell_counts_;         // pixels with depth per 4 x 4 cell
  std::vector<unsigned char> speckled_;  // per cell: its holes are filled
  cv::Mat values_;                       // a band of rows: depth (image unit), 0 without
  cv::Mat valid_;                        // the band: 1 with depth, 0 without
  cv::Mat value_sums_;                   // the band's window sums
  cv::Mat valid_counts_;
  cv::Mat squares_;  // the band: depth squared
  cv::Mat square_sums_;
};

}  // namespace stairnet
