#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "stairnet/head_decoder.hpp"

namespace stairnet {
namespace {

// A 64-pixel input with a 4 x 2 line grid: cells 32 pixels wide and 16 tall.
NetworkOutputs smallOutputs() {
  NetworkOutputs outputs;
  outputs.allocate(64, 4, 2);
  return outputs;
}

void setCell(NetworkOutputs& outputs, LineType type, int row, int col, float confidence,
             float start_x, float start_y, float end_x, float end_y) {
  outputs.confidenceMap(type).at<float>(row, col) = confidence;
  outputs.locationMap(type, kStartX).at<float>(row, col) = start_x;
  outputs.locationMap(type, kStartY).at<float>(row, col) = start_y;
  outputs.locationMap(type, kEndX).at<float>(row, col) = end_x;
  outputs.locationMap(type, kEndY).at<float>(row, col) = end_y;
}

TEST(HeadDecoder, UndoesTheCellNormalisedLocation) {
  NetworkOutputs outputs = smallOutputs();
  // Row 1, column 0: x = (0 + 0.25) * 32 = 8 and (0 + 0.75) * 32 = 24, y = (1 + 0.5) * 16 = 24.
  setCell(outputs, LineType::kConvex, 1, 0, 0.9f, 0.25f, 0.5f, 0.75f, 0.5f);
  std::vector<CellSegment> cells;
  decodeCells(outputs, LineType::kConvex, 0.5f, cells);
  ASSERT_EQ(cells.size(), 1u);
  const CellSegment& cell = cells[0];
  EXPECT_EQ(cell.type, LineType::kConvex);
  EXPECT_EQ(cell.row, 1);
  EXPECT_EQ(cell.col, 0);
  EXPECT_FLOAT_EQ(cell.confidence, 0.9f);
  EXPECT_FLOAT_EQ(cell.start.x, 8.0f);
  EXPECT_FLOAT_EQ(cell.start.y, 24.0f);
  EXPECT_FLOAT_EQ(cell.end.x, 24.0f);
  EXPECT_FLOAT_EQ(cell.end.y, 24.0f);
}

TEST(HeadDecoder, PutsTheLeftEndpointFirst) {
  NetworkOutputs outputs = smallOutputs();
  // Row 2, column 1, right end first: (1.75 * 32, 2.25 * 16) = (56, 36), (1.25 * 32, 2.75 * 16)
  // = (40, 44).
  setCell(outputs, LineType::kConcave, 2, 1, 0.8f, 0.75f, 0.25f, 0.25f, 0.75f);
  // A vertical piece, lower end first: the upper one (smaller y) goes first.
  setCell(outputs, LineType::kConcave, 3, 0, 0.8f, 0.5f, 0.75f, 0.5f, 0.25f);
  std::vector<CellSegment> cells;
  decodeCells(outputs, LineType::kConcave, 0.5f, cells);
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[0].type, LineType::kConcave);
  EXPECT_FLOAT_EQ(cells[0].start.x, 40.0f);
  EXPECT_FLOAT_EQ(cells[0].start.y, 44.0f);
  EXPECT_FLOAT_EQ(cells[0].end.x, 56.0f);
  EXPECT_FLOAT_EQ(cells[0].end.y, 36.0f);
  EXPECT_FLOAT_EQ(cells[1].start.y, 52.0f);  // (3 + 0.25) * 16
  EXPECT_FLOAT_EQ(cells[1].end.y, 60.0f);    // (3 + 0.75) * 16
}

TEST(HeadDecoder, KeepsOnlyCellsAboveTheThresholdInRasterOrderAndAppends) {
  NetworkOutputs outputs = smallOutputs();
  setCell(outputs, LineType::kConvex, 3, 1, 0.7f, 0.1f, 0.1f, 0.9f, 0.9f);
  setCell(outputs, LineType::kConvex, 0, 1, 0.6f, 0.1f, 0.1f, 0.9f, 0.9f);
  setCell(outputs, LineType::kConvex, 2, 0, 0.5f, 0.1f, 0.1f, 0.9f, 0.9f);  // not above 0.5
  // The other head is not read.
  setCell(outputs, LineType::kConcave, 1, 1, 0.99f, 0.1f, 0.1f, 0.9f, 0.9f);
  std::vector<CellSegment> cells(1);  // an earlier head's cell stays in front
  decodeCells(outputs, LineType::kConvex, 0.5f, cells);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells[1].row, 0);
  EXPECT_EQ(cells[1].col, 1);
  EXPECT_EQ(cells[2].row, 3);
  EXPECT_EQ(cells[2].col, 1);
}

TEST(HeadDecoder, DropsCellsWithNonFiniteLocationsOrConfidence) {
  NetworkOutputs outputs = smallOutputs();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  setCell(outputs, LineType::kConvex, 0, 0, 0.9f, nan, 0.5f, 0.75f, 0.5f);
  setCell(outputs, LineType::kConvex, 1, 0, 0.9f, 0.25f, 0.5f, 0.75f,
          std::numeric_limits<float>::infinity());
  setCell(outputs, LineType::kConvex, 2, 0, nan, 0.25f, 0.5f, 0.75f, 0.5f);
  setCell(outputs, LineType::kConvex, 3, 1, 0.9f, 0.25f, 0.5f, 0.75f, 0.5f);
  std::vector<CellSegment> cells;
  decodeCells(outputs, LineType::kConvex, 0.5f, cells);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].row, 3);
}

TEST(HeadDecoder, UndoesTheCellNormalisationOnTheStairNetGrid) {
  // 512 pixels, 64 x 32 cells: 16 pixels wide, 8 tall.
  NetworkOutputs outputs;
  outputs.allocate(512, 64, 32);
  // Cell (12, 5) with its piece written right to left: decoding puts the left endpoint first.
  outputs.confidenceMap(LineType::kConcave).at<float>(12, 5) = 0.8f;
  outputs.locationMap(LineType::kConcave, kStartX).at<float>(12, 5) = 0.75f;
  outputs.locationMap(LineType::kConcave, kStartY).at<float>(12, 5) = 0.25f;
  outputs.locationMap(LineType::kConcave, kEndX).at<float>(12, 5) = 0.25f;
  outputs.locationMap(LineType::kConcave, kEndY).at<float>(12, 5) = 1.0f;
  outputs.confidenceMap(LineType::kConcave).at<float>(3, 3) = 0.5f;   // not above 0.5
  outputs.confidenceMap(LineType::kConcave).at<float>(20, 7) = 0.9f;  // but no usable location
  outputs.locationMap(LineType::kConcave, kEndY).at<float>(20, 7) = std::nanf("");
  std::vector<CellSegment> cells;
  decodeCells(outputs, LineType::kConcave, 0.5f, cells);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].type, LineType::kConcave);
  EXPECT_EQ(cells[0].row, 12);
  EXPECT_EQ(cells[0].col, 5);
  EXPECT_FLOAT_EQ(cells[0].confidence, 0.8f);
  EXPECT_FLOAT_EQ(cells[0].start.x, (5 + 0.25f) * 16);
  EXPECT_FLOAT_EQ(cells[0].start.y, (12 + 1.0f) * 8);
  EXPECT_FLOAT_EQ(cells[0].end.x, (5 + 0.75f) * 16);
  EXPECT_FLOAT_EQ(cells[0].end.y, (12 + 0.25f) * 8);
  decodeCells(outputs, LineType::kConvex, 0.0f, cells);  // appends nothing: no convex cells
  EXPECT_EQ(cells.size(), 1u);
}

}  // namespace
}  // namespace stairnet
