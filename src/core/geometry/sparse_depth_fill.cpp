#include "stairnet/geometry/sparse_depth_fill.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include <opencv2/imgproc.hpp>

#include "stairnet/depth_pixel.hpp"

namespace stairnet {
namespace {

constexpr int kCellShift = 2;  // 4 x 4 pixel cells
constexpr int kCell = 1 << kCellShift;

}  // namespace

bool SparseDepthFiller::markSpeckledCells(int cell_rows, int cell_cols, int image_rows,
                                          int image_cols) {
  const auto count = [&](int r, int c) {
    if (r < 0 || c < 0 || r >= cell_rows || c >= cell_cols) return 0;
    return cell_counts_[static_cast<std::size_t>(r * cell_cols + c)];
  };
  const auto pixels = [&](int r, int c) {
    if (r < 0 || c < 0 || r >= cell_rows || c >= cell_cols) return 0;
    return (std::min(image_rows, (r + 1) * kCell) - r * kCell) *
           (std::min(image_cols, (c + 1) * kCell) - c * kCell);
  };
  speckled_.assign(static_cast<std::size_t>(cell_rows * cell_cols), 0);
  bool any = false;
  for (int r = 0; r < cell_rows; ++r) {
    for (int c = 0; c < cell_cols; ++c) {
      int block = 0, area = 0;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          block += count(r + dr, c + dc);
          area += pixels(r + dr, c + dc);
        }
      }
      if (block == 0 || block >= params_.max_valid_share * static_cast<float>(area)) continue;
      // Depth in at least two of the three cells on each side: a cell at a big hole's corner
      // has it in one cell on two of its sides.
      const auto seen = [&](int r0, int c0, int r1, int c1, int r2, int c2) {
        return (count(r0, c0) > 0) + (count(r1, c1) > 0) + (count(r2, c2) > 0) >= 2;
      };
      if (!seen(r - 1, c - 1, r - 1, c, r - 1, c + 1) ||
          !seen(r + 1, c - 1, r + 1, c, r + 1, c + 1) ||
          !seen(r - 1, c - 1, r, c - 1, r + 1, c - 1) ||
          !seen(r - 1, c + 1, r, c + 1, r + 1, c + 1)) {
        continue;
      }
      speckled_[static_cast<std::size_t>(r * cell_cols + c)] = 1;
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
  for (int row = 0; row < rows; ++row) {
    const DepthT* in = depth.ptr<DepthT>(row);
    int* counts = cell_counts_.data() + (row >> kCellShift) * cell_cols;
    for (int col = 0; col < cols; ++col) counts[col >> kCellShift] += hasDepth(in[col]) ? 1 : 0;
  }
  if (!markSpeckledCells(cell_rows, cell_cols, rows, cols)) return 0;

  // Window sums over the band of rows that holds the speckled cells (and their windows).
  int first_cell_row = cell_rows, last_cell_row = -1;
  for (int r = 0; r < cell_rows; ++r) {
    const auto* line = speckled_.data() + r * cell_cols;
    if (std::find(line, line + cell_cols, 1) == line + cell_cols) continue;
    first_cell_row = std::min(first_cell_row, r);
    last_cell_row = r;
  }
  const int radius = std::max(params_.radius, 1);
  const int band_first = std::max(0, first_cell_row * kCell - radius);
  const int band_end = std::min(rows, (last_cell_row + 1) * kCell + radius);
  values_.create(band_end - band_first, cols, CV_32FC1);
  valid_.create(values_.size(), CV_32FC1);
  squares_.create(values_.size(), CV_32FC1);
  for (int row = band_first; row < band_end; ++row) {
    const DepthT* in = depth.ptr<DepthT>(row);
    float* value = values_.ptr<float>(row - band_first);
    float* valid = valid_.ptr<float>(row - band_first);
    float* square = squares_.ptr<float>(row - band_first);
    for (int col = 0; col < cols; ++col) {
      const bool has = hasDepth(in[col]);
      value[col] = has ? static_cast<float>(in[col]) : 0.0f;
      square[col] = value[col] * value[col];
      valid[col] = has ? 1.0f : 0.0f;
    }
  }
  const cv::Size window(2 * radius + 1, 2 * radius + 1);
  cv::boxFilter(values_, value_sums_, CV_32F, window, cv::Point(-1, -1), false,
                cv::BORDER_CONSTANT);
  cv::boxFilter(squares_, square_sums_, CV_32F, window, cv::Point(-1, -1), false,
                cv::BORDER_CONSTANT);
  cv::boxFilter(valid_, valid_counts_, CV_32F, window, cv::Point(-1, -1), false,
                cv::BORDER_CONSTANT);

  depth.copyTo(filled);
  const float unit = std::is_same_v<DepthT, std::uint16_t> ? 0.001f : 1.0f;  // metres per value
  int filled_count = 0;
  for (int row = first_cell_row * kCell; row < std::min(rows, (last_cell_row + 1) * kCell); ++row) {
    const unsigned char* speckled = speckled_.data() + (row >> kCellShift) * cell_cols;
    const float* sums = value_sums_.ptr<float>(row - band_first);
    const float* counts = valid_counts_.ptr<float>(row - band_first);
    const float* squares = square_sums_.ptr<float>(row - band_first);
    DepthT* out = filled.ptr<DepthT>(row);
    for (int col = 0; col < cols; ++col) {
      if (!speckled[col >> kCellShift] || hasDepth(out[col]) || !(counts[col] >= 0.5f)) continue;
      const float mean = sums[col] / counts[col];
      // Depths that disagree beyond the noise lie on both sides of a depth jump: no fill.
      const float metres = mean * unit;
      const float spread =
          (params_.max_spread + params_.max_spread_per_m2 * metres * metres) / unit;
      if (squares[col] / counts[col] - mean * mean > spread * spread) continue;
      if constexpr (std::is_same_v<DepthT, std::uint16_t>) {
        out[col] = static_cast<std::uint16_t>(std::lround(mean));
      } else {
        out[col] = mean;
      }
      ++filled_count;
    }
  }
  return filled_count;
}

int SparseDepthFiller::fill(const cv::Mat& depth, cv::Mat& filled) {
  if (depth.empty()) return 0;
  if (depth.type() == CV_16UC1) return fillTyped<std::uint16_t>(depth, filled);
  if (depth.type() == CV_32FC1) return fillTyped<float>(depth, filled);
  return 0;
}

}  // namespace stairnet
