#include "stairnet/geometry/sparse_depth_fill.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "stairnet/depth_pixel.hpp"

namespace stairnet {
namespace {

constexpr int kCellShift = 2;  // 4 x 4 pixel cells
constexpr int kCell = 1 << kCellShift;
static_assert(kCell == 4, "a cell's count adds four columns");

}  // namespace

bool SparseDepthFiller::markSpeckledCells(int cell_rows, int cell_cols, int image_rows,
                                          int image_cols) {
  // Counts on a grid with a border of empty cells, so that every cell's 3 x 3 block is read
  // without bounds checks.
  const int padded_cols = cell_cols + 2;
  const auto padded = static_cast<std::size_t>((cell_rows + 2) * padded_cols);
  padded_counts_.assign(padded, 0);
  for (int r = 0; r < cell_rows; ++r) {
    std::copy_n(cell_counts_.data() + r * cell_cols, cell_cols,
                padded_counts_.data() + (r + 1) * padded_cols + 1);
  }
  // Each cell's 3 x 3 block sum: three cells along the row, then three such sums down.
  row_sums_.resize(padded);
  for (int r = 0; r < cell_rows + 2; ++r) {
    const int* in = padded_counts_.data() + r * padded_cols;
    int* out = row_sums_.data() + r * padded_cols;
    for (int c = 0; c < cell_cols; ++c) out[c] = in[c] + in[c + 1] + in[c + 2];
  }
  block_counts_.resize(static_cast<std::size_t>(cell_rows * cell_cols));
  for (int r = 0; r < cell_rows; ++r) {
    const int* up = row_sums_.data() + r * padded_cols;
    int* out = block_counts_.data() + r * cell_cols;
    for (int c = 0; c < cell_cols; ++c)
      out[c] = up[c] + up[c + padded_cols] + up[c + 2 * padded_cols];
  }
  speckled_.assign(static_cast<std::size_t>(cell_rows * cell_cols), 0);
  bool any = false;
  for (int r = 0; r < cell_rows; ++r) {
    for (int c = 0; c < cell_cols; ++c) {
      const auto cell = static_cast<std::size_t>(r * cell_cols + c);
      const int block = block_counts_[cell];
      if (block == 0) continue;
      // The block's pixels: the rectangle of its cells inside the image.
      const int area = (std::min(image_rows, (r + 2) * kCell) - std::max(0, (r - 1) * kCell)) *
                       (std::min(image_cols, (c + 2) * kCell) - std::max(0, (c - 1) * kCell));
      if (block >= params_.max_valid_share * static_cast<float>(area)) continue;
      // The block's rows above, at and below the cell, each from the column left of it.
      const int* up = padded_counts_.data() + r * padded_cols + c;
      const int* mid = up + padded_cols;
      const int* down = mid + padded_cols;
      // Depth in at least two of the three cells on each side: a cell at a big hole's corner
      // has it in one cell on two of its sides.
      const auto seen = [](int a, int b, int d) { return (a > 0) + (b > 0) + (d > 0) >= 2; };
      if (!seen(up[0], up[1], up[2]) || !seen(down[0], down[1], down[2]) ||
          !seen(up[0], mid[0], down[0]) || !seen(up[2], mid[2], down[2])) {
        continue;
      }
      speckled_[cell] = 1;
      any = true;
    }
  }
  return any;
}

template <typename DepthT>
int SparseDepthFiller::fillTyped(const cv::Mat& depth, cv::Mat& filled) {
  const int rows = depth.rows, cols = depth.cols;
  const int cell_rows = (rows + kCell - 1) >> kCellShift;
  const int cell_cols = (cols + kCell - 1) >> kCellShift;
  cell_counts_.assign(static_cast<std::size_t>(cell_rows * cell_cols), 0);
  // Per band of 4 rows, pixels with depth per column first (a loop that vectorizes), then per
  // cell the band's 4 columns.
  column_counts_.resize(static_cast<std::size_t>(cols));
  const int whole_cells = cols >> kCellShift;
  for (int cell_row = 0; cell_row < cell_rows; ++cell_row) {
    std::fill(column_counts_.begin(), column_counts_.end(), 0);
    std::uint16_t* column = column_counts_.data();
    for (int row = cell_row * kCell; row < std::min(rows, (cell_row + 1) * kCell); ++row) {
      const DepthT* in = depth.ptr<DepthT>(row);
      for (int col = 0; col < cols; ++col)
        column[col] = static_cast<std::uint16_t>(column[col] + (hasDepth(in[col]) ? 1 : 0));
    }
    int* counts = cell_counts_.data() + cell_row * cell_cols;
    for (int c = 0; c < whole_cells; ++c) {
      const std::uint16_t* band = column + (c << kCellShift);
      counts[c] = band[0] + band[1] + band[2] + band[3];
    }
    for (int col = whole_cells << kCellShift; col < cols; ++col) {
      counts[col >> kCellShift] += column[col];
    }
  }
  if (!markSpeckledCells(cell_rows, cell_cols, rows, cols)) return 0;

  // Each hole in a speckled cell sums its own window: the speckled cells are few in most
  // frames, and where a dark stair fills the view a hole's 25 reads cost about what window sums
  // over the whole image would. The fills are kept apart until the end, so that a frame without
  // any does not copy the image.
  fills_.clear();
  const int radius = std::max(params_.radius, 1);
  const double unit = std::is_same_v<DepthT, std::uint16_t> ? 0.001 : 1.0;  // metres per value
  for (int r = 0; r < cell_rows; ++r) {
    for (int c = 0; c < cell_cols; ++c) {
      if (!speckled_[static_cast<std::size_t>(r * cell_cols + c)]) continue;
      for (int row = r * kCell; row < std::min(rows, (r + 1) * kCell); ++row) {
        const DepthT* in = depth.ptr<DepthT>(row);
        for (int col = c * kCell; col < std::min(cols, (c + 1) * kCell); ++col) {
          if (hasDepth(in[col])) continue;
          double sum = 0.0, squares = 0.0;
          int count = 0;
          for (int y = std::max(0, row - radius); y <= std::min(rows - 1, row + radius); ++y) {
            const DepthT* window = depth.ptr<DepthT>(y);
            for (int x = std::max(0, col - radius); x <= std::min(cols - 1, col + radius); ++x) {
              if (!hasDepth(window[x])) continue;
              const double value = static_cast<double>(window[x]);
              sum += value;
              squares += value * value;
              ++count;
            }
          }
          if (count == 0) continue;
          const double mean = sum / count;
          // Depths that disagree beyond the noise lie on both sides of a depth jump: no fill.
          const double metres = mean * unit;
          const double spread =
              (params_.max_spread + params_.max_spread_per_m2 * metres * metres) / unit;
          if (squares / count - mean * mean > spread * spread) continue;
          fills_.emplace_back(row * cols + col, mean);
        }
      }
    }
  }
  if (fills_.empty()) return 0;
  depth.copyTo(filled);
  for (const auto& [index, mean] : fills_) {
    DepthT& out = filled.ptr<DepthT>(index / cols)[index % cols];
    if constexpr (std::is_same_v<DepthT, std::uint16_t>) {
      out = static_cast<std::uint16_t>(std::lround(mean));
    } else {
      out = static_cast<float>(mean);
    }
  }
  return static_cast<int>(fills_.size());
}

int SparseDepthFiller::fill(const cv::Mat& depth, cv::Mat& filled) {
  if (depth.empty()) return 0;
  if (depth.type() == CV_16UC1) return fillTyped<std::uint16_t>(depth, filled);
  if (depth.type() == CV_32FC1) return fillTyped<float>(depth, filled);
  return 0;
}

}  // namespace stairnet
