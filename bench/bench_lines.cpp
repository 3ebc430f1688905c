// Line heads: decoding + linking (paper: 2.1 ms for all CNN-output post-processing on an
// i9-13900; our target is <= 0.3 ms median on the 2-core CI machine) and the label encoder.
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "stairnet/head_decoder.hpp"
#include "stairnet/image_mapping.hpp"
#include "stairnet/letterbox.hpp"
#include "stairnet/line_encoder.hpp"
#include "stairnet/line_linker.hpp"

namespace stairnet {
namespace {

constexpr int kInput = 512;
constexpr int kGridRows = 64;
constexpr int kGridCols = 32;
constexpr int kSteps = 5;

// A staircase seen at an angle: per step a nosing (convex) and, 18 px lower, the inner corner
// (concave); slanted lines of 200-450 px in network-input pixels.
std::vector<LabeledLine> staircase() {
  std::vector<LabeledLine> lines;
  for (int i = 0; i < kSteps; ++i) {
    const float length = 200.0f + 62.5f * i;
    const float slope = i % 2 ? 0.12f : -0.08f;
    const float x1 = 40.0f + 8.0f * i;
    const float y1 = 110.0f + 62.0f * i;
    for (const LineType type : {LineType::kConvex, LineType::kConcave}) {
      const float dy = type == LineType::kConvex ? 0.0f : 18.0f;
      LabeledLine line;
      line.type = type;
      line.start = {x1, y1 + dy};
      line.end = {x1 + length, y1 + dy + slope * length};
      lines.push_back(line);
    }
  }
  return lines;
}

// Encoded ground truth plus low-level noise on the empty cells, the way a trained network's
// background looks; about one empty cell in ten rises above the 0.5 decode threshold.
NetworkOutputs noisyScene() {
  NetworkOutputs outputs;
  outputs.allocate(kInput, kGridRows, kGridCols);
  encodeLines(staircase(), outputs);
  cv::RNG rng(12345);
  for (int t = 0; t < kLineTypeCount; ++t) {
    const LineType type = static_cast<LineType>(t);
    cv::Mat conf = outputs.confidenceMap(type);
    for (int r = 0; r < kGridRows; ++r) {
      for (int c = 0; c < kGridCols; ++c) {
        if (conf.at<float>(r, c) > 0.0f) continue;
        conf.at<float>(r, c) = rng.uniform(0.0f, 0.55f);
        for (int ch = 0; ch < kLocationChannels; ++ch) {
          outputs.locationMap(type, ch).at<float>(r, c) = rng.uniform(0.0f, 1.0f);
        }
      }
    }
  }
  return outputs;
}

// What PostProcessor does per frame for the lines: decode at the reporting threshold (0.5),
// link, and map cells and lines to the 640 x 480 camera image.
void BM_DecodeAndLink(benchmark::State& state) {
  const NetworkOutputs outputs = noisyScene();
  const Letterbox letterbox({640, 480}, kInput);
  LineLinker linker;
  std::vector<CellSegment> type_cells;
  std::vector<StairLine> type_lines;
  std::vector<CellSegment> image_cells;
  std::vector<StairLine> image_lines;
  for (auto _ : state) {
    image_cells.clear();
    image_lines.clear();
    for (int t = 0; t < kLineTypeCount; ++t) {
      type_cells.clear();
      type_lines.clear();
      decodeCells(outputs, static_cast<LineType>(t), 0.5f, type_cells);
      for (const CellSegment& cell : type_cells) image_cells.push_back(toImage(cell, letterbox));
      linker.link(type_cells, kInput, type_lines);
      for (const StairLine& line : type_lines) image_lines.push_back(toImage(line, letterbox));
    }
    benchmark::DoNotOptimize(image_lines.data());
    benchmark::ClobberMemory();
  }
  if (image_lines.size() != 2 * kSteps) {
    state.SkipWithError("the staircase was not recovered: wrong number of lines");
  }
  state.counters["cells"] = static_cast<double>(image_cells.size());
  state.counters["lines"] = static_cast<double>(image_lines.size());
}
BENCHMARK(BM_DecodeAndLink)->Unit(benchmark::kMicrosecond);

void BM_EncodeLines(benchmark::State& state) {
  const std::vector<LabeledLine> lines = staircase();
  NetworkOutputs outputs;
  outputs.allocate(kInput, kGridRows, kGridCols);
  std::array<cv::Mat, kLineTypeCount> masks;
  for (auto _ : state) {
    encodeLines(lines, outputs, &masks);
    benchmark::DoNotOptimize(outputs.confidence[0].data);
    benchmark::ClobberMemory();
  }
  state.counters["lines"] = static_cast<double>(lines.size());
}
BENCHMARK(BM_EncodeLines)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace stairnet
