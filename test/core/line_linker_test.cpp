#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "line_linker_helpers.hpp"

namespace stairnet {
namespace {

using namespace test;  // line_linker_helpers.hpp

TEST(LineLinking, StraightHorizontal) {
  const std::vector<LabeledLine> truth = {makeLine(LineType::kConvex, 40, 100.5f, 460, 100.5f)};
  const std::vector<StairLine> lines = encodeDecodeLink(truth);
  expectRecovered(truth, lines);
  EXPECT_NEAR(lines.at(0).slope, 0.0, 1e-6);
  EXPECT_NEAR(lines.at(0).intercept, 100.5, 1e-4);
}

TEST(LineLinking, HorizontalOnACellBorder) {
  // y = 200 is the border of rows 24 and 25: both rows receive the pieces.
  const std::vector<LabeledLine> truth = {makeLine(LineType::kConcave, 64, 200, 300, 200)};
  expectRecovered(truth, encodeDecodeLink(truth));
}

TEST(LineLinking, SlantedBothWays) {
  const std::vector<LabeledLine> rising = {makeLine(LineType::kConvex, 60, 150, 360, 240)};
  const std::vector<LabeledLine> falling = {makeLine(LineType::kConcave, 100, 400, 400, 310)};
  const std::vector<StairLine> up = encodeDecodeLink(rising);
  expectRecovered(rising, up);
  EXPECT_NEAR(up.at(0).slope, 0.3, 1e-4);
  const std::vector<StairLine> down = encodeDecodeLink(falling);
  expectRecovered(falling, down);
  EXPECT_NEAR(down.at(0).slope, -0.3, 1e-4);
}

TEST(LineLinking, ShortLines) {
  // About 40 px: an end has only one or two cells above 0.75, depending on where the line
  // starts inside its cell. Every start offset across one cell, flat and slanted.
  for (int step = 0; step < 32; ++step) {
    const float x = 200.0f + 0.5f * step;
    const std::vector<LabeledLine> truth = {
        makeLine(LineType::kConvex, x, 60.5f, x + 40, 60.5f),
        makeLine(LineType::kConvex, x + 100, 150, x + 138, 162),
        makeLine(LineType::kConcave, x - 100, 300, x - 61, 290)};
    SCOPED_TRACE("start x " + std::to_string(x));
    expectRecovered(truth, encodeDecodeLink(truth));
  }
}

TEST(LineLinking, LoneCellsThatContinueNoLineAreDropped) {
  const LabeledLine gt = makeLine(LineType::kConvex, 40, 100.5f, 460, 100.5f);
  const auto add_noise = [](NetworkOutputs& outputs) {
    // Far from the line (col 20, row 40), and in the row below its left end (col 3, row 13)
    // holding a steep piece (52, 108)-(60, 112) that stays 7.5 px from the line.
    for (const cv::Point cell : {cv::Point(20, 40), cv::Point(3, 13)}) {
      outputs.confidenceMap(LineType::kConvex).at<float>(cell) = 0.95f;
      outputs.locationMap(LineType::kConvex, kStartX).at<float>(cell) = 0.25f;
      outputs.locationMap(LineType::kConvex, kStartY).at<float>(cell) = 0.5f;
      outputs.locationMap(LineType::kConvex, kEndX).at<float>(cell) = 0.75f;
      outputs.locationMap(LineType::kConvex, kEndY).at<float>(cell) = 1.0f;
    }
  };
  const std::vector<StairLine> lines = encodeDecodeLink({gt}, {}, add_noise);
  expectRecovered({gt}, lines);
  EXPECT_NEAR(lines.at(0).slope, 0.0, 1e-6);
}

TEST(LineLinking, LongLine) {
  const std::vector<LabeledLine> truth = {makeLine(LineType::kConvex, 16, 250, 496, 262)};
  expectRecovered(truth, encodeDecodeLink(truth));
}

TEST(LineLinking, ParallelLinesStayApart) {
  // A staircase: edges with aligned ends, 16 px apart vertically, horizontal and slanted.
  for (const float slope : {0.0f, 0.3f, -0.3f}) {
    for (const float spacing : {16.0f, 20.0f}) {
      std::vector<LabeledLine> truth;
      for (int i = 0; i < 5; ++i) {
        const float y = 150.5f + spacing * i;
        truth.push_back(makeLine(LineType::kConvex, 80, y, 400, y + slope * 320));
      }
      SCOPED_TRACE("slope " + std::to_string(slope) + " spacing " + std::to_string(spacing));
      expectRecovered(truth, encodeDecodeLink(truth));
    }
  }
}

TEST(LineLinking, ParallelLinesTwelvePixelsApart) {
  // The closest edges that must stay apart: 12 px, with the cells of neighbouring lines
  // touching on the grid. 3 lines keep all end cells within the top-50 budget.
  for (const float slope : {0.0f, 0.2f}) {
    std::vector<LabeledLine> truth;
    for (int i = 0; i < 3; ++i) {
      const float y = 200.25f + 12.0f * i;
      truth.push_back(makeLine(LineType::kConcave, 100, y, 420, y + slope * 320));
    }
    SCOPED_TRACE("slope " + std::to_string(slope));
    expectRecovered(truth, encodeDecodeLink(truth));
  }
}

TEST(LineLinking, TouchingConvexAndConcaveInAdjacentRows) {
  // A nosing and the inner corner just below it: rows 12 and 13, linked per type.
  const std::vector<LabeledLine> truth = {makeLine(LineType::kConvex, 40, 100, 400, 101),
                                          makeLine(LineType::kConcave, 40, 106, 400, 107)};
  expectRecovered(truth, encodeDecodeLink(truth));
}

TEST(LineLinking, SplitGroupsMergeIntoOneLine) {
  const LabeledLine gt = makeLine(LineType::kConvex, 40, 200, 460, 230);
  // Remove cells in the middle of the left end cluster: that end now has two groups, so the
  // line starts as three groups.
  const auto remove_cells = [](NetworkOutputs& outputs) {
    cv::Mat conf = outputs.confidenceMap(LineType::kConvex);
    conf.colRange(6, 8).setTo(0.0f);
  };
  const std::vector<StairLine> lines = encodeDecodeLink({gt}, {}, remove_cells);
  expectRecovered({gt}, lines);

  // Without merging the same cells stay apart: proof that the merge step did the work.
  LinkerParams no_merge;
  no_merge.endpoint_merge_distance = -1.0f;
  no_merge.line_merge_distance = -1.0f;
  EXPECT_EQ(encodeDecodeLink({gt}, no_merge, remove_cells).size(), 3u);
  EXPECT_EQ(encodeDecodeLink({gt}, no_merge).size(), 2u);  // the two Gaussian end clusters
}

TEST(LineLinking, CloseEndpointsMergeGroupsWhoseFitsDisagree) {
  // Two detections of one edge in rows 12 and 13: a flat one and a noisy one whose slope (0.18)
  // puts it 6.3 px away at the flat group's centre, so the line test fails; their left ends
  // are 4.9 px apart (4.4 px vertically).
  std::vector<CellSegment> cells;
  const auto add = [&cells](int row, int col, cv::Point2f a, cv::Point2f b) {
    CellSegment cell;
    cell.row = row;
    cell.col = col;
    cell.confidence = 0.9f;
    cell.start = a;
    cell.end = b;
    cells.push_back(cell);
  };
  add(12, 2, {40, 100}, {48, 100});
  add(12, 3, {48, 100}, {64, 100});
  add(13, 2, {42, 104.5f}, {48, 105.5f});
  add(13, 3, {48, 105.5f}, {64, 108.5f});
  LinkerParams params;
  params.cell_join_distance = 1.0f;  // keep the two rows in separate groups
  const auto link = [&cells](const LinkerParams& p) {
    LineLinker linker(p);
    std::vector<StairLine> lines;
    linker.link(cells, kInput, lines);
    return lines;
  };
  std::vector<StairLine> lines = link(params);
  ASSERT_EQ(lines.size(), 1u) << describe(lines);
  EXPECT_EQ(lines[0].cell_count, 4);
  EXPECT_FLOAT_EQ(lines[0].start.x, 40.0f);
  EXPECT_FLOAT_EQ(lines[0].end.x, 64.0f);

  LinkerParams no_endpoint_rule = params;
  no_endpoint_rule.endpoint_merge_distance = 2.0f;
  EXPECT_EQ(link(no_endpoint_rule).size(), 2u);
  LinkerParams looser_lines = no_endpoint_rule;
  looser_lines.line_merge_distance = 7.0f;  // now the line test alone merges them
  EXPECT_EQ(link(looser_lines).size(), 1u);
  // With the default join distance the rows are one group from the start.
  lines = link({});
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].cell_count, 4);
}

TEST(LineLinking, ParametersAreHonoured) {
  const LabeledLine gt = makeLine(LineType::kConvex, 40, 100.5f, 460, 100.5f);
  NetworkOutputs outputs;
  outputs.allocate(kInput, kRows, kCols);
  encodeLines({gt}, outputs);
  const cv::Mat conf = outputs.confidenceMap(LineType::kConvex);
  const int positive = cv::countNonZero(conf);
  const int above_default = cv::countNonZero(conf > 0.75f);
  ASSERT_EQ(positive, 27);  // columns 2..28
  ASSERT_GT(above_default, 4);
  ASSERT_LT(above_default, positive);
  std::vector<CellSegment> cells;
  decodeCells(outputs, LineType::kConvex, 0.0f, cells);
  ASSERT_EQ(static_cast<int>(cells.size()), positive);

  const auto link = [&cells](const LinkerParams& params) {
    LineLinker linker(params);
    std::vector<StairLine> lines;
    linker.link(cells, kInput, lines);
    return lines;
  };

  // Default threshold: the cells above 0.75, mean confidence of exactly those.
  std::vector<StairLine> lines = link({});
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].cell_count, above_default);
  double mean = 0.0;
  for (const CellSegment& c : cells) mean += c.confidence > 0.75f ? c.confidence : 0.0f;
  EXPECT_NEAR(lines[0].confidence, mean / above_default, 1e-6);

  // Lower threshold: every cell (the midpoint is e^-0.5 = 0.61), one group without merging.
  LinkerParams low;
  low.confidence_threshold = 0.5f;
  lines = link(low);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].cell_count, positive);

  // Threshold above every cell: nothing.
  LinkerParams high;
  high.confidence_threshold = 0.9999f;
  EXPECT_TRUE(link(high).empty());

  // max_cells: the best 6 are three per end (symmetric labels); still one line.
  LinkerParams few;
  few.max_cells = 6;
  lines = link(few);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].cell_count, 6);
  EXPECT_LT(distance(lines[0].start, gt.start), kEndpointTolerance);
  EXPECT_LT(distance(lines[0].end, gt.end), kEndpointTolerance);
  few.max_cells = 2;  // one cell per end: two lone cells that continue each other
  lines = link(few);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].cell_count, 2);
  few.max_cells = 1;  // a lone cell
  EXPECT_TRUE(link(few).empty());
  few.max_cells = 0;
  EXPECT_TRUE(link(few).empty());

  // min_group_cells counts the cells of the merged line.
  LinkerParams big_groups;
  big_groups.min_group_cells = above_default;
  EXPECT_EQ(link(big_groups).size(), 1u);
  big_groups.min_group_cells = above_default + 1;
  EXPECT_TRUE(link(big_groups).empty());
  big_groups.max_cells = 2;
  big_groups.min_group_cells = 3;
  EXPECT_TRUE(link(big_groups).empty());
}

TEST(LineLinking, EmptyInputGivesNoLinesAndKeepsExistingOutput) {
  LineLinker linker;
  std::vector<StairLine> lines(1);
  linker.link({}, kInput, lines);
  EXPECT_EQ(lines.size(), 1u);
  EXPECT_TRUE(encodeDecodeLink({}).empty());
}

TEST(LineLinking, VerticalGroupGivesFiniteLine) {
  // Degenerate fit: all endpoints share x = 100.
  std::vector<CellSegment> cells(2);
  cells[0].row = 10;
  cells[1].row = 11;
  cells[0].col = cells[1].col = 6;
  cells[0].confidence = cells[1].confidence = 0.9f;
  cells[0].start = {100, 80};
  cells[0].end = {100, 88};
  cells[1].start = {100, 88};
  cells[1].end = {100, 96};
  LineLinker linker;
  std::vector<StairLine> lines;
  linker.link(cells, kInput, lines);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(std::isfinite(lines[0].slope));
  EXPECT_TRUE(std::isfinite(lines[0].intercept));
  EXPECT_TRUE(std::isfinite(lines[0].start.y));
  EXPECT_FLOAT_EQ(lines[0].start.x, 100.0f);
  EXPECT_NEAR(lines[0].start.y, 88.0f, 1e-4);
}

}  // namespace
}  // namespace stairnet
