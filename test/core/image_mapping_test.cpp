#include <gtest/gtest.h>

#include "stairnet/image_mapping.hpp"

namespace stairnet {
namespace {

// 640 x 480 into 512: padded to 640 x 640 (80 rows on top), scale 0.8. Input (x, y) is image
// (x / 0.8, y / 0.8 - 80).
const Letterbox kLetterbox({640, 480}, 512);

TEST(ImageMapping, CellSegmentEndpointsGoThroughTheLetterboxInverse) {
  CellSegment cell;
  cell.type = LineType::kConcave;
  cell.row = 3;
  cell.col = 5;
  cell.confidence = 0.75f;
  cell.start = {80.0f, 104.0f};
  cell.end = {160.0f, 184.0f};
  const CellSegment mapped = toImage(cell, kLetterbox);
  EXPECT_NEAR(mapped.start.x, 100.0f, 1e-4f);
  EXPECT_NEAR(mapped.start.y, 50.0f, 1e-4f);
  EXPECT_NEAR(mapped.end.x, 200.0f, 1e-4f);
  EXPECT_NEAR(mapped.end.y, 150.0f, 1e-4f);
  EXPECT_EQ(mapped.type, LineType::kConcave);
  EXPECT_EQ(mapped.row, 3);
  EXPECT_EQ(mapped.col, 5);
  EXPECT_FLOAT_EQ(mapped.confidence, 0.75f);
}

TEST(ImageMapping, CellSegmentGivenRightEndFirstComesOutLeftEndFirst) {
  CellSegment cell;
  cell.start = {160.0f, 184.0f};
  cell.end = {80.0f, 104.0f};
  const CellSegment mapped = toImage(cell, kLetterbox);
  EXPECT_NEAR(mapped.start.x, 100.0f, 1e-4f);
  EXPECT_NEAR(mapped.end.x, 200.0f, 1e-4f);
}

TEST(ImageMapping, StairLineKeepsItsSlopeAndMovesItsIntercept) {
  // y = 0.5 x + 100 from (0, 100) to (200, 200) in the input; in the image the endpoints are
  // (0, 45) and (250, 170): y = 0.5 x + 45.
  StairLine line;
  line.type = LineType::kConvex;
  line.start = {0.0f, 100.0f};
  line.end = {200.0f, 200.0f};
  line.slope = 0.5;
  line.intercept = 100.0;
  line.confidence = 0.6f;
  line.cell_count = 7;
  const StairLine mapped = toImage(line, kLetterbox);
  EXPECT_NEAR(mapped.start.x, 0.0f, 1e-4f);
  EXPECT_NEAR(mapped.start.y, 45.0f, 1e-4f);
  EXPECT_NEAR(mapped.end.x, 250.0f, 1e-4f);
  EXPECT_NEAR(mapped.end.y, 170.0f, 1e-4f);
  EXPECT_DOUBLE_EQ(mapped.slope, 0.5);
  EXPECT_NEAR(mapped.intercept, 45.0, 1e-4);
  EXPECT_FLOAT_EQ(mapped.confidence, 0.6f);
  EXPECT_EQ(mapped.cell_count, 7);
  // The mapped line passes through its mapped endpoints.
  EXPECT_NEAR(mapped.slope * mapped.end.x + mapped.intercept, mapped.end.y, 1e-3);
}

TEST(ImageMapping, PortraitLetterboxShiftsX) {
  // 480 x 640 into 256: 80 columns of padding on the left, scale 0.4.
  const Letterbox portrait({480, 640}, 256);
  StairLine line;
  line.start = {40.0f, 20.0f};
  line.end = {120.0f, 20.0f};
  line.slope = 0.0;
  line.intercept = 20.0;
  const StairLine mapped = toImage(line, portrait);
  EXPECT_NEAR(mapped.start.x, 20.0f, 1e-4f);  // 40 / 0.4 - 80
  EXPECT_NEAR(mapped.end.x, 220.0f, 1e-4f);   // 120 / 0.4 - 80
  EXPECT_NEAR(mapped.start.y, 50.0f, 1e-4f);  // 20 / 0.4
  EXPECT_NEAR(mapped.intercept, 50.0, 1e-4);
}

}  // namespace
}  // namespace stairnet
