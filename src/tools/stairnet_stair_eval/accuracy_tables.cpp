#include "accuracy_tables.hpp"

#include <cmath>
#include <cstdio>

namespace stairnet {
namespace eval {

void printRows(const std::string& title, const std::vector<eval::FrameResult>& frames,
               std::vector<eval::Row>& rows) {
  rows.clear();
  for (const eval::DistanceBin& bin : eval::reportBins()) {
    rows.push_back(eval::makeRow(bin.label(), frames, bin.low, bin.high));
  }
  rows.push_back(eval::makeRow("0.5-3.0 m", frames, 0.5, 3.0));
  rows.push_back(eval::makeRow("all", frames, 0.0, 1e9));
  std::printf("\n%s\n", title.c_str());
  // Detection rate: frames with at least two visible steps (one lone surface is no stair);
  // count exact among those; errors and direction over the detected frames.
  std::printf("%-10s %6s %6s %6s | %-13s | %-13s | %-13s | %6s | %-13s | %6s | %-6s %-6s | %5s\n",
              "distance", "frames", ">=2vis", "detect", "rise mm", "run mm", "width mm", "count",
              "count <= 3 m", "dir", "nosing", "yaw", "ms");
  std::printf("%-10s %6s %6s %6s | %-13s | %-13s | %-13s | %6s | %-13s | %6s | %-6s %-6s | %5s\n",
              "", "", "steps", "%", "med / p95", "med / p95", "med / p95", "exact%",
              "frames exact%", "right%", "med mm", "med deg", "mean");
  const auto percent = [](int a, int b) { return b > 0 ? 100.0 * a / b : NAN; };
  for (const eval::Row& row : rows) {
    std::printf(
        "%-10s %6d %6d %5.1f%% | %5.1f / %5.1f | %5.1f / %5.1f | %5.1f / %5.1f | %5.1f%% | "
        "%5d %5.1f%% | %5.1f%% | %6.1f %6.2f | %5.2f\n",
        row.label.c_str(), row.frames, row.multi_step, percent(row.detected_multi, row.multi_step),
        1e3 * row.rise.median, 1e3 * row.rise.p95, 1e3 * row.run.median, 1e3 * row.run.p95,
        1e3 * row.width.median, 1e3 * row.width.p95, percent(row.count_exact, row.multi_step),
        row.near_multi, percent(row.near_count_exact, row.near_multi),
        percent(row.direction_right, row.detected), 1e3 * row.nosing.median, row.yaw.median,
        row.mean_geometry_ms);
  }
}

bool checkTargets(const eval::Row& row, bool network) {
  const double rise_median = network ? 0.015 : 0.005;
  const double rise_p95 = network ? INFINITY : 0.015;
  bool pass = row.rise.median <= rise_median && row.run.median <= rise_median &&
              row.rise.p95 <= rise_p95 && row.run.p95 <= rise_p95;
  std::printf("targets 0.5-3 m: rise/run median <= %.0f mm%s", 1e3 * rise_median,
              network ? "" : ", 95th <= 15 mm");
  if (network) {
    const double count =
        row.multi_step > 0 ? static_cast<double>(row.count_exact) / row.multi_step : 0;
    const double direction =
        row.detected > 0 ? static_cast<double>(row.direction_right) / row.detected : 0;
    pass = pass && count >= 0.90 && direction >= 0.98;
    std::printf(", step count exact >= 90 %%, direction >= 98 %%");
  }
  std::printf(": %s\n", pass ? "PASS" : "FAIL");
  return pass;
}

void writeJson(std::ostream& out, const std::string& name, const std::vector<eval::Row>& rows,
               bool last) {
  const auto number = [](double v) {
    if (!std::isfinite(v)) return std::string("null");
    char text[32];
    std::snprintf(text, sizeof(text), "%.6g", v);
    return std::string(text);
  };
  const auto summary = [&](const eval::Summary& s) {
    return "{\"count\": " + std::to_string(s.count) + ", \"median\": " + number(s.median) +
           ", \"p95\": " + number(s.p95) + "}";
  };
  out << "  \"" << name << "\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const eval::Row& r = rows[i];
    out << "    {\"distance\": \"" << r.label << "\", \"frames\": " << r.frames
        << ", \"with_visible_steps\": " << r.with_steps << ", \"detected\": " << r.detected
        << ", \"multi_step_frames\": " << r.multi_step
        << ", \"detected_multi_step\": " << r.detected_multi
        << ", \"step_count_exact\": " << r.count_exact
        << ", \"near_multi_step_frames\": " << r.near_multi
        << ", \"near_step_count_exact\": " << r.near_count_exact
        << ", \"direction_right\": " << r.direction_right
        << ", \"rise_error_m\": " << summary(r.rise) << ", \"run_error_m\": " << summary(r.run)
        << ", \"width_error_m\": " << summary(r.width)
        << ", \"nosing_error_m\": " << summary(r.nosing)
        << ", \"yaw_error_deg\": " << summary(r.yaw)
        << ", \"mean_geometry_ms\": " << number(r.mean_geometry_ms) << "}"
        << (i + 1 < rows.size() ? "," : "") << "\n";
  }
  out << "  ]" << (last ? "" : ",") << "\n";
}

}  // namespace eval
}  // namespace stairnet
