#include "source_tables.hpp"

#include <cmath>
#include <cstdio>
#include <functional>

namespace stairnet {
namespace eval {
namespace {

std::vector<FrameResult> select(const std::vector<FrameResult>& frames,
                                const std::function<bool(const FrameResult&)>& keep) {
  std::vector<FrameResult> kept;
  for (const FrameResult& frame : frames) {
    if (keep(frame)) kept.push_back(frame);
  }
  return kept;
}

std::string number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

}  // namespace

std::array<std::vector<Row>, 3> printSourceTables(const SourceResults& results) {
  std::array<std::vector<Row>, 3> tables;
  const auto percent = [](int a, int b) { return b > 0 ? 100.0 * a / b : NAN; };
  for (std::size_t s = 0; s < kEvaluatedSources.size(); ++s) {
    const std::vector<FrameResult>& seen = results.seen[s];
    if (seen.empty()) continue;  // a source not evaluated (--depth-only)
    const std::vector<FrameResult> descending_steps = select(
        seen, [](const FrameResult& f) { return !f.gt_ascending && f.gt_visible_steps >= 2; });
    const std::vector<FrameResult> descending_edge = select(
        seen, [](const FrameResult& f) { return !f.gt_ascending && f.gt_visible_steps <= 1; });
    std::vector<Row>& rows = tables[s];
    rows.push_back(makeRow("0.5-3.0 m", seen, 0.5, 3.0));
    rows.push_back(makeRow("all", seen, 0.0, 1e9));
    rows.push_back(makeRow("desc steps", descending_steps, 0.0, 1e9));
    rows.push_back(makeRow("desc edge", descending_edge, 0.0, 1e9));
    rows.push_back(makeRow("blind 0.5-3", results.blind[s], 0.5, 3.0));
    rows.push_back(makeRow("blind all", results.blind[s], 0.0, 1e9));

    std::printf(
        "\nsurface source %s (desc steps: descending, >= 2 steps visible; desc edge: at "
        "most the top edge; blind: every network output empty)\n",
        surfaceSourceName(kEvaluatedSources[s]));
    std::printf("%-12s %6s %6s %6s %6s | %-13s | %-13s | %6s\n", "rows", "frames", ">=2vis",
                "detect", "count", "rise mm", "run mm", "dir");
    std::printf("%-12s %6s %6s %6s %6s | %-13s | %-13s | %6s\n", "", "", "steps", "%", "exact%",
                "med / p95", "med / p95", "right%");
    for (const Row& row : rows) {
      std::printf("%-12s %6d %6d %5.1f%% %5.1f%% | %5.1f / %5.1f | %5.1f / %5.1f | %5.1f%%\n",
                  row.label.c_str(), row.frames, row.multi_step,
                  percent(row.detected_multi, row.multi_step),
                  percent(row.count_exact, row.multi_step), 1e3 * row.rise.median,
                  1e3 * row.rise.p95, 1e3 * row.run.median, 1e3 * row.run.p95,
                  percent(row.direction_right, row.detected));
    }
    // Frames with only the top edge in view: a drop-off, descending, its edge (the stair frame's
    // origin) within 5 cm of the true top nosing. Those showing no edge cannot have one.
    int drop_offs = 0, top_edge = 0;
    for (const FrameResult& f : descending_edge) {
      if (f.gt_visible_steps != 1) continue;
      ++top_edge;
      drop_offs += f.detected && f.steps == 0 && f.direction_right && f.nosing_error <= 0.05;
    }
    std::printf(
        "drop-off %s: %.1f %% of %d frames with only the top edge (descending, edge "
        "within 5 cm; %d more show no edge, not scored)\n",
        surfaceSourceName(kEvaluatedSources[s]), percent(drop_offs, top_edge), top_edge,
        static_cast<int>(descending_edge.size()) - top_edge);
  }
  return tables;
}

void writeSourceJson(std::ostream& out, const std::array<std::vector<Row>, 3>& tables) {
  const auto summary = [](const Summary& s) {
    return "{\"count\": " + std::to_string(s.count) + ", \"median\": " + number(s.median) +
           ", \"p95\": " + number(s.p95) + "}";
  };
  out << "  \"by_source\": {\n";
  for (std::size_t s = 0; s < tables.size(); ++s) {
    out << "    \"" << surfaceSourceName(kEvaluatedSources[s]) << "\": [\n";
    for (std::size_t i = 0; i < tables[s].size(); ++i) {
      const Row& r = tables[s][i];
      out << "      {\"rows\": \"" << r.label << "\", \"frames\": " << r.frames
          << ", \"multi_step_frames\": " << r.multi_step
          << ", \"detected_multi_step\": " << r.detected_multi << ", \"detected\": " << r.detected
          << ", \"step_count_exact\": " << r.count_exact
          << ", \"direction_right\": " << r.direction_right
          << ", \"rise_error_m\": " << summary(r.rise) << ", \"run_error_m\": " << summary(r.run)
          << "}" << (i + 1 < tables[s].size() ? "," : "") << "\n";
    }
    out << "    ]" << (s + 1 < tables.size() ? "," : "") << "\n";
  }
  out << "  }";
}

}  // namespace eval
}  // namespace stairnet
