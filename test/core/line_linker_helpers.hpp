#pragma once

// Shared by the line linker's tests: ground-truth lines through perfect head tensors, the
// decoder and the linker, and the check that they come back.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stairnet/head_decoder.hpp"
#include "stairnet/line_encoder.hpp"
#include "stairnet/line_linker.hpp"

namespace stairnet {
namespace test {

constexpr int kInput = 512;
constexpr int kRows = 64;
constexpr int kCols = 32;
constexpr float kEndpointTolerance = 2.0f;  // input pixels

inline LabeledLine makeLine(LineType type, float x1, float y1, float x2, float y2) {
  LabeledLine line;
  line.type = type;
  line.start = {x1, y1};
  line.end = {x2, y2};
  return line;
}

// Ground truth -> perfect head tensors -> decoded cells -> linked lines (both types).
// `edit` may change the tensors before decoding (e.g. to remove cells).
inline std::vector<StairLine> encodeDecodeLink(
    const std::vector<LabeledLine>& truth, const LinkerParams& params = {},
    const std::function<void(NetworkOutputs&)>& edit = {}) {
  NetworkOutputs outputs;
  outputs.allocate(kInput, kRows, kCols);
  encodeLines(truth, outputs);
  if (edit) edit(outputs);
  LineLinker linker(params);
  std::vector<StairLine> lines;
  for (int t = 0; t < kLineTypeCount; ++t) {
    std::vector<CellSegment> cells;
    decodeCells(outputs, static_cast<LineType>(t), 0.0f, cells);
    linker.link(cells, kInput, lines);
  }
  return lines;
}

inline double distance(cv::Point2f a, cv::Point2f b) { return std::hypot(a.x - b.x, a.y - b.y); }

inline std::string describe(const std::vector<StairLine>& lines) {
  std::string text;
  for (const StairLine& l : lines) {
    text += std::string(lineTypeName(l.type)) + " (" + std::to_string(l.start.x) + ", " +
            std::to_string(l.start.y) + ")-(" + std::to_string(l.end.x) + ", " +
            std::to_string(l.end.y) + ") cells " + std::to_string(l.cell_count) + "\n";
  }
  return text;
}

// Each ground-truth line (left endpoint first) is found exactly once, with the right type and
// both endpoints within `tolerance`; no extra lines.
inline void expectRecovered(const std::vector<LabeledLine>& truth,
                            const std::vector<StairLine>& lines,
                            float tolerance = kEndpointTolerance) {
  ASSERT_EQ(lines.size(), truth.size()) << describe(lines);
  std::vector<bool> used(lines.size(), false);
  for (const LabeledLine& gt : truth) {
    cv::Point2f left = gt.start;
    cv::Point2f right = gt.end;
    if (left.x > right.x) std::swap(left, right);
    bool found = false;
    for (size_t i = 0; i < lines.size() && !found; ++i) {
      if (used[i] || lines[i].type != gt.type) continue;
      if (distance(lines[i].start, left) <= tolerance &&
          distance(lines[i].end, right) <= tolerance) {
        used[i] = found = true;
      }
    }
    EXPECT_TRUE(found) << lineTypeName(gt.type) << " line (" << left.x << ", " << left.y << ")-("
                       << right.x << ", " << right.y << ") not recovered; got\n"
                       << describe(lines);
  }
  for (const StairLine& line : lines) {
    // Endpoints lie on the reported fit.
    EXPECT_NEAR(line.start.y, line.slope * line.start.x + line.intercept, 1e-3);
    EXPECT_NEAR(line.end.y, line.slope * line.end.x + line.intercept, 1e-3);
    EXPECT_LE(line.start.x, line.end.x);
    EXPECT_GT(line.confidence, 0.75f);
    EXPECT_LE(line.confidence, 1.0f);
    EXPECT_GE(line.cell_count, 2);  // lone cells are dropped
  }
}

}  // namespace test
}  // namespace stairnet
