// The line linker with the letterbox: lines through it land on the camera image's lines, and
// endpoints are clipped to the image region; and no allocation once warm.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "allocation_counter.hpp"
#include "line_linker_helpers.hpp"
#include "stairnet/image_mapping.hpp"
#include "stairnet/letterbox.hpp"

namespace stairnet {
namespace {

using namespace test;  // line_linker_helpers.hpp

TEST(LineLinking, ThroughTheLetterboxEndpointsLandOnTheImageLines) {
  // Lines drawn in a 640 x 480 camera image, letter-boxed to 512 (scale 0.8, 80 px padding).
  const Letterbox letterbox({640, 480}, kInput);
  const std::vector<std::pair<cv::Point2f, cv::Point2f>> image_lines = {
      {{50, 120}, {600, 150}}, {{80, 260}, {560, 230}}, {{100, 400}, {500, 400}}};
  std::vector<LabeledLine> truth;
  for (size_t i = 0; i < image_lines.size(); ++i) {
    truth.push_back(makeLine(i % 2 ? LineType::kConcave : LineType::kConvex, 0, 0, 0, 0));
    truth.back().start = letterbox.imageToInput(image_lines[i].first);
    truth.back().end = letterbox.imageToInput(image_lines[i].second);
  }
  const std::vector<StairLine> input_lines = encodeDecodeLink(truth);
  expectRecovered(truth, input_lines);
  std::vector<StairLine> image_result;
  for (const StairLine& line : input_lines) image_result.push_back(toImage(line, letterbox));
  const float image_tolerance = static_cast<float>(kEndpointTolerance / letterbox.scale());
  for (size_t i = 0; i < image_lines.size(); ++i) {
    bool found = false;
    for (const StairLine& line : image_result) {
      found |= line.type == truth[i].type &&
               distance(line.start, image_lines[i].first) <= image_tolerance &&
               distance(line.end, image_lines[i].second) <= image_tolerance;
    }
    EXPECT_TRUE(found) << "image line " << i << " not found in\n" << describe(image_result);
  }
  for (size_t i = 0; i < input_lines.size(); ++i) {
    const StairLine& mapped = image_result[i];
    EXPECT_DOUBLE_EQ(mapped.slope, input_lines[i].slope);
    EXPECT_NEAR(mapped.start.y, mapped.slope * mapped.start.x + mapped.intercept, 1e-3);
    EXPECT_NEAR(mapped.end.y, mapped.slope * mapped.end.x + mapped.intercept, 1e-3);
    EXPECT_EQ(mapped.cell_count, input_lines[i].cell_count);
    EXPECT_FLOAT_EQ(mapped.confidence, input_lines[i].confidence);
  }

  CellSegment cell;
  cell.start = {256, 80};
  cell.end = {272, 88};
  const CellSegment mapped_cell = toImage(cell, letterbox);
  EXPECT_NEAR(mapped_cell.start.x, 320.0f, 1e-4);  // 256 / 0.8
  EXPECT_NEAR(mapped_cell.start.y, 20.0f, 1e-4);   // 80 / 0.8 - 80
  EXPECT_NEAR(mapped_cell.end.x, 340.0f, 1e-4);
  EXPECT_NEAR(mapped_cell.end.y, 30.0f, 1e-4);
}

// Two cells on y = 0.5 x + offset, x in [0, 32] (columns 0 and 1).
std::vector<CellSegment> slantedCells(float offset) {
  std::vector<CellSegment> cells(2);
  cells[0].row = static_cast<int>(offset / 8);
  cells[1].row = cells[0].row + 1;
  cells[0].col = 0;
  cells[1].col = 1;
  cells[0].confidence = cells[1].confidence = 0.9f;
  cells[0].start = {0, offset};
  cells[0].end = {16, offset + 8};
  cells[1].start = {16, offset + 8};
  cells[1].end = {32, offset + 16};
  return cells;
}

TEST(LineLinking, EndpointsAreClippedToTheImageRegion) {
  // The line y = 0.5 x + 20 enters the region (top at y = 24) at x = 8.
  LineLinker linker;
  std::vector<StairLine> lines;
  linker.link(slantedCells(20), kInput, cv::Rect2f(0, 24, kInput, kInput - 48), lines);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NEAR(lines[0].start.x, 8.0f, 1e-4);
  EXPECT_NEAR(lines[0].start.y, 24.0f, 1e-4);
  EXPECT_NEAR(lines[0].end.x, 32.0f, 1e-4);
  EXPECT_NEAR(lines[0].end.y, 36.0f, 1e-4);
  EXPECT_NEAR(lines[0].slope, 0.5, 1e-9);
  EXPECT_NEAR(lines[0].intercept, 20.0, 1e-6);
  // Without a region the whole input square bounds it: nothing to clip here.
  lines.clear();
  linker.link(slantedCells(20), kInput, lines);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NEAR(lines[0].start.x, 0.0f, 1e-4);
  EXPECT_NEAR(lines[0].start.y, 20.0f, 1e-4);
}

TEST(LineLinking, LineWhollyInTheLetterboxPaddingIsDropped) {
  // y from 20 to 36, the region starts at y = 40.
  LineLinker linker;
  std::vector<StairLine> lines;
  linker.link(slantedCells(20), kInput, cv::Rect2f(0, 40, kInput, kInput - 80), lines);
  EXPECT_TRUE(lines.empty()) << describe(lines);
}

TEST(LineLinking, ClippedEndpointsMapInsideTheCameraImage) {
  // 640x480 into 512: scale 0.8, 80 image rows of padding on top (input rows 0-64). A fit from
  // input y = 60 would end at image y = 60 / 0.8 - 80 = -5; clipped, it starts on row 0.
  const Letterbox letterbox(cv::Size(640, 480), kInput);
  const cv::Rect2f region(letterbox.imageToInput({0, 0}), letterbox.imageToInput({640, 480}));
  LineLinker linker;
  std::vector<StairLine> lines;
  linker.link(slantedCells(60), kInput, region, lines);
  ASSERT_EQ(lines.size(), 1u);
  const StairLine mapped = toImage(lines[0], letterbox);
  EXPECT_NEAR(mapped.start.x, 10.0f, 1e-3);  // input x = 8
  EXPECT_NEAR(mapped.start.y, 0.0f, 1e-3);
  EXPECT_GE(mapped.start.y, -1e-3f);
  EXPECT_NEAR(mapped.end.x, 40.0f, 1e-3);
  EXPECT_NEAR(mapped.end.y, 76.0f / 0.8f - 80.0f, 1e-3);
}

TEST(LineLinking, NoAllocationOnceWarm) {
  NetworkOutputs outputs;
  outputs.allocate(kInput, kRows, kCols);
  std::vector<LabeledLine> truth;
  for (int i = 0; i < 5; ++i) {
    truth.push_back(makeLine(LineType::kConvex, 60, 120.5f + 40 * i, 420, 160.5f + 40 * i));
  }
  encodeLines(truth, outputs);
  LineLinker linker;
  std::vector<CellSegment> cells;
  std::vector<StairLine> lines;
  cells.reserve(kRows * kCols);
  lines.reserve(64);
  const auto frame = [&] {
    cells.clear();
    lines.clear();
    decodeCells(outputs, LineType::kConvex, 0.0f, cells);
    linker.link(cells, kInput, lines);
  };
  frame();
  ASSERT_EQ(lines.size(), truth.size());
  const test::AllocationCounter counter;
  frame();
  frame();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(lines.size(), truth.size());
}

}  // namespace
}  // namespace stairnet
