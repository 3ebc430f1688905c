#include "stairnet/line_linker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace stairnet {
namespace {

// Below this spread of x (px^2) a group has no usable slope (all its points share one x).
constexpr double kMinVarianceX = 1e-6;

double pointToSegmentDistance(const cv::Point2f& p, const cv::Point2f& a, const cv::Point2f& b) {
  const double dx = double(b.x) - a.x;
  const double dy = double(b.y) - a.y;
  const double length_squared = dx * dx + dy * dy;
  double t = 0.0;
  if (length_squared > 0.0) {
    t = std::clamp(((double(p.x) - a.x) * dx + (double(p.y) - a.y) * dy) / length_squared, 0.0,
                   1.0);
  }
  return std::hypot(double(p.x) - (a.x + t * dx), double(p.y) - (a.y + t * dy));
}

// Pieces of different cells can only meet on a shared cell border, where one piece's endpoint
// lies, so the smallest endpoint-to-segment distance is the distance between the segments.
double segmentDistance(const CellSegment& a, const CellSegment& b) {
  return std::min({pointToSegmentDistance(a.start, b.start, b.end),
                   pointToSegmentDistance(a.end, b.start, b.end),
                   pointToSegmentDistance(b.start, a.start, a.end),
                   pointToSegmentDistance(b.end, a.start, a.end)});
}

bool joined(const CellSegment& a, const CellSegment& b, double join_distance) {
  return std::abs(a.row - b.row) <= 1 && std::abs(a.col - b.col) <= 1 &&
         segmentDistance(a, b) <= join_distance;
}

// Below this |slope| a line is treated as horizontal when clipping (its y hardly changes).
constexpr double kMinClipSlope = 1e-9;

// The part of y = slope * x + intercept, x in [x_min, x_max], inside `region`; false when none.
bool clipToRegion(double slope, double intercept, const cv::Rect2f& region, double& x_min,
                  double& x_max) {
  const double left = region.x, right = double(region.x) + region.width;
  const double top = region.y, bottom = double(region.y) + region.height;
  x_min = std::max(x_min, left);
  x_max = std::min(x_max, right);
  if (std::abs(slope) > kMinClipSlope) {
    const double x_at_top = (top - intercept) / slope;
    const double x_at_bottom = (bottom - intercept) / slope;
    x_min = std::max(x_min, std::min(x_at_top, x_at_bottom));
    x_max = std::min(x_max, std::max(x_at_top, x_at_bottom));
  } else if (intercept < top || intercept > bottom) {
    return false;
  }
  return x_min <= x_max;
}

}  // namespace

LineLinker::LineLinker(LinkerParams params) : params_(params) {}

void LineLinker::link(const std::vector<CellSegment>& cells, int input_size,
                      std::vector<StairLine>& lines) {
  link(cells, input_size,
       cv::Rect2f(0.0f, 0.0f, static_cast<float>(input_size), static_cast<float>(input_size)),
       lines);
}

void LineLinker::link(const std::vector<CellSegment>& cells, int input_size,
                      const cv::Rect2f& image_region, std::vector<StairLine>& lines) {
  // 1. Threshold, then sort by confidence (ties by input order, so results are deterministic).
  order_.clear();
  for (int i = 0; i < static_cast<int>(cells.size()); ++i) {
    if (cells[i].confidence > params_.confidence_threshold) order_.push_back(i);
  }
  std::sort(order_.begin(), order_.end(), [&cells](int a, int b) {
    if (cells[a].confidence != cells[b].confidence) {
      return cells[a].confidence > cells[b].confidence;
    }
    return a < b;
  });
  // 2. Keep the best max_cells and group them 8-connected on the grid, joining neighbours only
  //    when their segments continue each other (flood fill; the kept set is small, so a
  //    pairwise neighbour test is cheaper than a grid lookup).
  const int kept = std::min(static_cast<int>(order_.size()), std::max(0, params_.max_cells));
  order_.resize(kept);
  group_of_cell_.assign(kept, -1);
  const double join_distance = params_.cell_join_distance;
  int group_count = 0;
  for (int seed = 0; seed < kept; ++seed) {
    if (group_of_cell_[seed] >= 0) continue;
    if (group_count == static_cast<int>(groups_.size())) groups_.emplace_back();
    std::vector<int>& members = groups_[group_count];
    members.clear();  // keeps its capacity: no allocation once warm
    members.push_back(seed);
    group_of_cell_[seed] = group_count;
    for (size_t next = 0; next < members.size(); ++next) {
      const CellSegment& current = cells[order_[members[next]]];
      for (int other = seed + 1; other < kept; ++other) {
        if (group_of_cell_[other] < 0 && joined(current, cells[order_[other]], join_distance)) {
          group_of_cell_[other] = group_count;
          members.push_back(other);
        }
      }
    }
    ++group_count;
  }

  // 3.-4. Fit y = kx + b over the segment endpoints of each group. Small groups are dropped only
  //       after merging (step 5): with the Gaussian labels a short line (~40 px) often has one
  //       confident cell at an end, which must still join the rest of its line; a lone cell that
  //       continues no other group is dropped just as the paper drops single-cell groups.
  const auto refit = [](GroupFit& fit) {
    const double mean_x = fit.sum_x / fit.n;
    const double mean_y = fit.sum_y / fit.n;
    const double var_x = fit.sum_xx / fit.n - mean_x * mean_x;
    if (var_x > kMinVarianceX) {
      fit.slope = (fit.sum_xy / fit.n - mean_x * mean_y) / var_x;
      fit.intercept = mean_y - fit.slope * mean_x;
    } else {
      // All points share one x: no slope to estimate. A horizontal line through the mean keeps
      // the output finite (stair lines are near horizontal anyway).
      fit.slope = 0.0;
      fit.intercept = mean_y;
    }
  };
  fits_.clear();
  for (int g = 0; g < group_count; ++g) {
    const std::vector<int>& members = groups_[g];
    GroupFit fit;
    fit.min_x = cells[order_[members[0]]].start.x;
    fit.max_x = fit.min_x;
    for (int member : members) {
      const CellSegment& cell = cells[order_[member]];
      for (const cv::Point2f& p : {cell.start, cell.end}) {
        const double x = p.x;
        const double y = p.y;
        fit.n += 1.0;
        fit.sum_x += x;
        fit.sum_y += y;
        fit.sum_xx += x * x;
        fit.sum_xy += x * y;
        fit.min_x = std::min(fit.min_x, x);
        fit.max_x = std::max(fit.max_x, x);
      }
      fit.confidence_sum += cell.confidence;
    }
    fit.cell_count = static_cast<int>(members.size());
    refit(fit);
    fits_.push_back(fit);
  }

  // 5. Merge pairs until nothing changes.
  const double endpoint_distance = params_.endpoint_merge_distance;
  const double line_distance = params_.line_merge_distance;
  const auto y_at = [](const GroupFit& fit, double x) { return fit.slope * x + fit.intercept; };
  const auto endpoints_close = [&](const GroupFit& a, const GroupFit& b, bool left) {
    const double xa = left ? a.min_x : a.max_x;
    const double xb = left ? b.min_x : b.max_x;
    const double dy = y_at(a, xa) - y_at(b, xb);
    // The vertical limit keeps the aligned ends of two parallel stair edges (>= ~12 px apart at
    // S = 512) from merging, which the distance alone would allow.
    return std::hypot(xa - xb, dy) <= endpoint_distance && std::abs(dy) <= line_distance;
  };
  const auto lines_coincide = [&](const GroupFit& a, const GroupFit& b) {
    const double slope_difference = a.slope - b.slope;
    // "Parallel": the gap between the lines changes by less than line_distance across the image,
    // which covers the two end clusters of one line, whose fits agree and whose intersection
    // is numerically anywhere.
    bool meet = std::abs(slope_difference) * input_size <= line_distance;
    if (!meet) {
      const double x = (b.intercept - a.intercept) / slope_difference;
      meet = x >= 0.0 && x <= input_size;
    }
    if (!meet) return false;
    const double centre_a = 0.5 * (a.min_x + a.max_x);
    const double centre_b = 0.5 * (b.min_x + b.max_x);
    return std::abs(y_at(a, centre_a) - y_at(b, centre_a)) <= line_distance &&
           std::abs(y_at(a, centre_b) - y_at(b, centre_b)) <= line_distance;
  };
  bool merged = true;
  while (merged) {
    merged = false;
    for (size_t i = 0; i < fits_.size(); ++i) {
      GroupFit& a = fits_[i];
      if (!a.alive) continue;
      for (size_t j = i + 1; j < fits_.size(); ++j) {
        GroupFit& b = fits_[j];
        if (!b.alive) continue;
        if (!(endpoints_close(a, b, true) || endpoints_close(a, b, false) ||
              lines_coincide(a, b))) {
          continue;
        }
        a.n += b.n;
        a.sum_x += b.sum_x;
        a.sum_y += b.sum_y;
        a.sum_xx += b.sum_xx;
        a.sum_xy += b.sum_xy;
        a.min_x = std::min(a.min_x, b.min_x);
        a.max_x = std::max(a.max_x, b.max_x);
        a.confidence_sum += b.confidence_sum;
        a.cell_count += b.cell_count;
        b.alive = false;
        refit(a);
        merged = true;
      }
    }
  }

  const LineType type = cells.empty() ? LineType::kConvex : cells.front().type;
  for (const GroupFit& fit : fits_) {
    if (!fit.alive || fit.cell_count < params_.min_group_cells) continue;
    double x_min = fit.min_x, x_max = fit.max_x;
    if (!clipToRegion(fit.slope, fit.intercept, image_region, x_min, x_max)) continue;
    // Clamped as well: float rounding must not put an end a hair outside the region.
    const auto end_at = [&](double x) {
      return cv::Point2f(
          std::clamp(static_cast<float>(x), image_region.x, image_region.x + image_region.width),
          std::clamp(static_cast<float>(y_at(fit, x)), image_region.y,
                     image_region.y + image_region.height));
    };
    StairLine line;
    line.type = type;
    line.start = end_at(x_min);
    line.end = end_at(x_max);
    line.slope = fit.slope;
    line.intercept = fit.intercept;
    line.confidence = static_cast<float>(fit.confidence_sum / fit.cell_count);
    line.cell_count = fit.cell_count;
    lines.push_back(line);
  }
}

}  // namespace stairnet
