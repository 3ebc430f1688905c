#include "eval_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stairnet {
namespace eval {

std::string DistanceBin::label() const {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f-%.1f m", low, high);
  return text;
}

const std::vector<DistanceBin>& reportBins() {
  static const std::vector<DistanceBin> bins = {{0.5, 1.0}, {1.0, 2.0}, {2.0, 3.0}, {3.0, 4.0}};
  return bins;
}

Summary summarise(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  Summary summary;
  summary.count = static_cast<int>(values.size());
  if (values.empty()) {
    summary.median = summary.p95 = NAN;
    return summary;
  }
  std::sort(values.begin(), values.end());
  // Nearest-rank percentiles.
  const auto rank = [&](double q) {
    const auto index = static_cast<std::size_t>(std::ceil(q * values.size())) - 1;
    return values[std::min(values.size() - 1, index)];
  };
  summary.median = rank(0.5);
  summary.p95 = rank(0.95);
  return summary;
}

Row makeRow(const std::string& label, const std::vector<FrameResult>& frames, double low,
            double high) {
  Row row;
  row.label = label;
  std::vector<double> rise, run, width, nosing, yaw;
  double ms = 0.0;
  for (const FrameResult& f : frames) {
    if (!(f.distance >= low && f.distance < high)) continue;
    ++row.frames;
    ms += f.geometry_ms;
    if (f.gt_visible_steps >= 1) {
      ++row.with_steps;
      if (f.detected) ++row.detected;
    }
    if (f.gt_visible_steps >= 2) {
      ++row.multi_step;
      if (f.detected) ++row.detected_multi;
      if (f.detected && f.steps == f.gt_visible_steps) ++row.count_exact;
    }
    if (f.gt_near_steps >= 2) {
      ++row.near_multi;
      if (f.detected && f.near_steps == f.gt_near_steps) ++row.near_count_exact;
    }
    if (!f.detected) continue;
    if (f.direction_right) ++row.direction_right;
    rise.push_back(f.rise_error);
    run.push_back(f.run_error);
    width.push_back(f.width_error);
    nosing.push_back(f.nosing_error);
    yaw.push_back(f.yaw_error_deg);
  }
  row.rise = summarise(rise);
  row.run = summarise(run);
  row.width = summarise(width);
  row.nosing = summarise(nosing);
  row.yaw = summarise(yaw);
  row.mean_geometry_ms = row.frames > 0 ? ms / row.frames : 0.0;
  return row;
}

}  // namespace eval
}  // namespace stairnet
