// SurfaceSegmenter's first step: the 8-connected components of a class's pixels.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "stairnet/geometry/surface_segmentation.hpp"

namespace stairnet {

void SurfaceSegmenter::labelComponents(const SurfacePoints& points, cv::Size /*image_size*/,
                                       int stride, int max_gap, const BridgeDepthCheck& bridge) {
  component_fits_.clear();
  order_.clear();
  component_start_.clear();
  const int n = static_cast<int>(points.size());
  if (n == 0) return;
  stride = std::max(stride, 1);

  // 8-connected components on the cloud's own pixel grid (so a strided cloud stays connected),
  // across holes of up to max_gap cells: the sensor's depth drops out in speckles, and a
  // surface's valid pixels alone fall apart into crumbs. Union-find over row runs: a surface of
  // thousands of pixels is a few runs per row, so this touches each point once and needs no
  // image-sized buffer. Runs need the points in raster order (the cloud builder's); other
  // orders are sorted first.
  max_gap = std::max(max_gap, 0);
  cell_.resize(static_cast<std::size_t>(n));
  bool raster = true;
  // A power-of-two stride divides by a shift, rounding towards zero like `/` (idivs cost more).
  int shift = 0;
  while (shift < 30 && (2 << shift) <= stride) ++shift;
  const bool by_shift = (1 << shift) == stride;
  const auto divide = [&](int v) {
    return stride == 1 ? v : by_shift ? (v + ((v >> 31) & (stride - 1))) >> shift : v / stride;
  };
  int previous = std::numeric_limits<int>::min();  // the last cell, kept out of memory
  for (int i = 0; i < n; ++i) {
    const cv::Point& pixel = points.pixels[static_cast<std::size_t>(i)];
    const int cell = (divide(pixel.y) << 15) | divide(pixel.x);  // rows, columns < 2^15
    raster = raster && cell >= previous;
    previous = cell_[static_cast<std::size_t>(i)] = cell;
  }
  sorted_.resize(static_cast<std::size_t>(n));
  std::iota(sorted_.begin(), sorted_.end(), 0);
  // cells[k]: the cell of sorted_[k] (the cloud's own cells when they are in raster order).
  const int* cells = cell_.data();
  if (!raster) {
    std::stable_sort(sorted_.begin(), sorted_.end(), [this](int a, int b) {
      return cell_[static_cast<std::size_t>(a)] < cell_[static_cast<std::size_t>(b)];
    });
    sorted_cell_.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      sorted_cell_[static_cast<std::size_t>(k)] =
          cell_[static_cast<std::size_t>(sorted_[static_cast<std::size_t>(k)])];
    }
    cells = sorted_cell_.data();
  }

  // A hole is bridged only where the depth either side agrees (`bridge`): at a step's edge the
  // sensor drops out too, and the surfaces either side lie a tread or a riser apart.
  const bool check_depth = bridge.tolerance > 0.0;
  const auto range_of = [&](int k) {
    return (points.points[static_cast<std::size_t>(sorted_[static_cast<std::size_t>(k)])] -
            points.origin)
        .norm();
  };
  // Median range of sorted_[k - 1, k + 1] clipped to [begin, end).
  const auto local_range = [&](int k, int begin, int end) {
    float values[3];
    int count = 0;
    for (int j = std::max(begin, k - 1); j <= std::min(end - 1, k + 1); ++j) {
      values[count++] = range_of(j);
    }
    std::sort(values, values + count);
    return values[count / 2];
  };
  const auto same_depth = [&](float a, float b) {
    const float r = 0.5f * (a + b);
    return std::abs(a - b) <=
           static_cast<float>(bridge.tolerance + bridge.tolerance_per_m2 * r * r);
  };

  // Runs: maximal stretches of one row whose columns follow each other (in sorted_ order).
  runs_.clear();
  for (int k = 0; k < n;) {
    const int first = cells[k];
    int last = first;
    int end = k + 1;
    while (end < n) {
      const int cell = cells[end];
      if ((cell >> 15) != (first >> 15) || cell - last > 1 + max_gap) break;
      if (check_depth && cell - last > 1) {
        int row_end = end;
        while (row_end < n && row_end < end + 2 && (cells[row_end] >> 15) == (first >> 15)) {
          ++row_end;
        }
        if (!same_depth(local_range(end - 1, k, end), local_range(end + 1, end, row_end))) break;
      }
      last = cell;
      ++end;
    }
    runs_.push_back({first >> 15, first & 0x7fff, last & 0x7fff, k, end - k});
    k = end;
  }
  const int run_count = static_cast<int>(runs_.size());
  parent_.resize(static_cast<std::size_t>(run_count));
  std::iota(parent_.begin(), parent_.end(), 0);
  int* parent = parent_.data();
  const auto find = [parent](int i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];  // path halving
      i = parent[i];
    }
    return i;
  };
  const auto join = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  // Each run joins the runs of the rows up to max_gap + 1 above whose columns come within
  // max_gap + 1 of it (diagonal neighbours included).
  const int rows = runs_.empty() ? 0 : runs_.back().row + 1;
  row_first_run_.assign(static_cast<std::size_t>(rows) + 1, -1);
  for (int r = run_count - 1; r >= 0; --r) {
    row_first_run_[static_cast<std::size_t>(runs_[static_cast<std::size_t>(r)].row)] = r;
  }
  const int reach = 1 + max_gap;
  for (int r = 0; r < run_count; ++r) {
    const Run& run = runs_[static_cast<std::size_t>(r)];
    for (int row = std::max(0, run.row - reach); row < run.row; ++row) {
      for (int a = row_first_run_[static_cast<std::size_t>(row)];
           a >= 0 && a < run_count && runs_[static_cast<std::size_t>(a)].row == row; ++a) {
        const Run& above = runs_[static_cast<std::size_t>(a)];
        if (above.last_col < run.first_col - reach) continue;
        if (above.first_col > run.last_col + reach) break;
        const bool bridged = run.row - row > 1 || above.last_col < run.first_col - 1 ||
                             above.first_col > run.last_col + 1;
        if (check_depth && bridged) {
          // Compare the two runs near the middle of their overlap.
          const int col =
              (std::max(above.first_col, run.first_col) + std::min(above.last_col, run.last_col)) /
              2;
          const auto nearest = [&](const Run& of) {
            int lo = of.begin, hi = of.begin + of.count - 1;
            while (lo < hi) {
              const int mid = (lo + hi) / 2;
              const int mid_col = cells[mid] & 0x7fff;
              if (mid_col < col)
                lo = mid + 1;
              else
                hi = mid;
            }
            return local_range(lo, of.begin, of.begin + of.count);
          };
          if (!same_depth(nearest(above), nearest(run))) continue;
        }
        join(r, a);
      }
    }
  }

  // Compact component ids (1-based, so that component_start_ keeps label 0 empty), counts,
  // and the points grouped by component, in raster order within each.
  component_of_.resize(static_cast<std::size_t>(run_count));
  int label_count = 1;
  for (int r = 0; r < run_count; ++r) {
    const int root = find(r);
    component_of_[static_cast<std::size_t>(r)] =
        root == r ? label_count++ : component_of_[static_cast<std::size_t>(root)];
  }
  component_start_.assign(static_cast<std::size_t>(label_count) + 1, 0);
  for (int r = 0; r < run_count; ++r) {
    component_start_[static_cast<std::size_t>(component_of_[static_cast<std::size_t>(r)]) + 1] +=
        runs_[static_cast<std::size_t>(r)].count;
  }
  for (int label = 0; label < label_count; ++label) {
    component_start_[static_cast<std::size_t>(label) + 1] +=
        component_start_[static_cast<std::size_t>(label)];
  }
  order_.resize(static_cast<std::size_t>(n));
  component_fill_.assign(component_start_.begin(), component_start_.end() - 1);
  for (int r = 0; r < run_count; ++r) {
    const Run& run = runs_[static_cast<std::size_t>(r)];
    int& fill =
        component_fill_[static_cast<std::size_t>(component_of_[static_cast<std::size_t>(r)])];
    std::copy_n(sorted_.begin() + run.begin, run.count, order_.begin() + fill);
    fill += run.count;
  }
}

}  // namespace stairnet
