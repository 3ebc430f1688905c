#include "stairnet/geometry/sparse_depth_fill.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

namespace stairnet {
namespace {

// A plane at 2 m of which only one pixel in seven keeps its depth (a dark surface's specks).
cv::Mat speckledPlane(int rows, int cols) {
  cv::Mat depth(rows, cols, CV_16UC1, cv::Scalar(0));
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      if ((3 * row + 5 * col) % 7 == 0) depth.at<std::uint16_t>(row, col) = 2000;
    }
  }
  return depth;
}

TEST(SparseDepthFill, TheSpecksHolesTakeTheirNeighboursDepth) {
  const cv::Mat depth = speckledPlane(120, 160);
  cv::Mat filled;
  SparseDepthFiller filler;
  const int count = filler.fill(depth, filled);
  ASSERT_EQ(filled.type(), CV_16UC1);
  // Away from the image's border (its cells have no depth on one side) every hole is filled,
  // with the plane's depth; the measured pixels keep theirs.
  const cv::Rect inner(8, 8, 144, 104);
  const int inner_holes = cv::countNonZero(depth(inner) == 0);
  EXPECT_GE(count, inner_holes);
  EXPECT_LT(count, cv::countNonZero(depth == 0));
  EXPECT_EQ(cv::countNonZero(filled(inner) == 0), 0);
  EXPECT_EQ(cv::countNonZero((filled != 2000) & (filled != 0)), 0);
  EXPECT_EQ(cv::countNonZero((depth != 0) & (filled != depth)), 0);
}

TEST(SparseDepthFill, ASlopeIsFilledWithItsLocalDepth) {
  // Depth growing by 2 mm per column (a floor seen from a low camera): a hole takes its window's
  // mean, within two columns' steps.
  cv::Mat depth = speckledPlane(60, 200);
  for (int row = 0; row < depth.rows; ++row) {
    for (int col = 0; col < depth.cols; ++col) {
      auto& value = depth.at<std::uint16_t>(row, col);
      if (value != 0) value = static_cast<std::uint16_t>(1000 + 2 * col);
    }
  }
  cv::Mat filled;
  ASSERT_GT(SparseDepthFiller().fill(depth, filled), 0);
  int checked = 0;
  for (int row = 8; row < 52; ++row) {
    for (int col = 8; col < 192; ++col) {
      if (depth.at<std::uint16_t>(row, col) != 0) continue;
      EXPECT_NEAR(filled.at<std::uint16_t>(row, col), 1000 + 2 * col, 4.0) << row << " " << col;
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000);
}

TEST(SparseDepthFill, DenseDepthWithEdgeLossesIsLeftAlone) {
  // A dense plane that lost a pixel row at every depth edge (every 20 rows), a pixel column
  // every 30 columns and a few single pixels: no speckle to fill, and `filled` stays untouched.
  cv::Mat depth(120, 160, CV_16UC1, cv::Scalar(1500));
  for (int row = 10; row < depth.rows; row += 20) depth.row(row).setTo(0);
  for (int col = 15; col < depth.cols; col += 30) depth.col(col).setTo(0);
  for (int i = 0; i < 40; ++i) depth.at<std::uint16_t>((i * 37) % 120, (i * 53) % 160) = 0;
  cv::Mat filled;
  EXPECT_EQ(SparseDepthFiller().fill(depth, filled), 0);
  EXPECT_TRUE(filled.empty());
}

TEST(SparseDepthFill, ABigHoleInTheSpecklesStaysAHole) {
  // Beyond the speckled surface's end (out of range, or nothing there) no depth is invented.
  cv::Mat depth = speckledPlane(120, 160);
  const cv::Rect hole(60, 40, 40, 40);
  depth(hole).setTo(0);
  cv::Mat filled;
  ASSERT_GT(SparseDepthFiller().fill(depth, filled), 0);
  EXPECT_EQ(cv::countNonZero(filled(hole)), 0);
  // Around it the specks are filled as before.
  EXPECT_EQ(cv::countNonZero(filled(cv::Rect(8, 8, 40, 104)) == 0), 0);
}

TEST(SparseDepthFill, NoDepthIsInventedAcrossADepthJump) {
  // Two speckled surfaces, at 1.5 m left of column 80 and at 2.5 m right of it (a step's edge
  // against the floor far behind): a hole whose window holds both stays a hole, the others
  // take their own surface's depth.
  cv::Mat depth = speckledPlane(120, 160);
  for (int row = 0; row < depth.rows; ++row) {
    for (int col = 0; col < depth.cols; ++col) {
      auto& value = depth.at<std::uint16_t>(row, col);
      if (value != 0) value = col < 80 ? 1500 : 2500;
    }
  }
  cv::Mat filled;
  ASSERT_GT(SparseDepthFiller().fill(depth, filled), 0);
  EXPECT_EQ(cv::countNonZero((filled > 1500) & (filled < 2500)), 0);
  EXPECT_EQ(cv::countNonZero(filled(cv::Rect(8, 8, 60, 104)) == 0), 0);
  EXPECT_EQ(cv::countNonZero(filled(cv::Rect(92, 8, 60, 104)) == 0), 0);
}

TEST(SparseDepthFill, MetresWithNaNHolesFillLikeMillimetres) {
  const cv::Mat millimetres = speckledPlane(120, 160);
  cv::Mat metres(millimetres.size(), CV_32FC1);
  for (int row = 0; row < metres.rows; ++row) {
    for (int col = 0; col < metres.cols; ++col) {
      const std::uint16_t mm = millimetres.at<std::uint16_t>(row, col);
      // Holes as NaN, infinity and zero: none of them is depth.
      const float none = (row + col) % 3 == 0   ? std::numeric_limits<float>::quiet_NaN()
                         : (row + col) % 3 == 1 ? std::numeric_limits<float>::infinity()
                                                : 0.0f;
      metres.at<float>(row, col) = mm != 0 ? 0.001f * mm : none;
    }
  }
  cv::Mat from_mm, from_m;
  SparseDepthFiller filler;
  const int count_mm = filler.fill(millimetres, from_mm);
  const int count_m = filler.fill(metres, from_m);
  EXPECT_EQ(count_m, count_mm);
  ASSERT_EQ(from_m.type(), CV_32FC1);
  int compared = 0;
  for (int row = 0; row < metres.rows; ++row) {
    for (int col = 0; col < metres.cols; ++col) {
      const std::uint16_t mm = from_mm.at<std::uint16_t>(row, col);
      if (mm == 0) continue;
      EXPECT_FLOAT_EQ(from_m.at<float>(row, col), 2.0f);
      ++compared;
    }
  }
  EXPECT_GT(compared, count_mm);
}

TEST(SparseDepthFill, OtherImagesFillNothing) {
  cv::Mat filled;
  SparseDepthFiller filler;
  EXPECT_EQ(filler.fill(cv::Mat(), filled), 0);
  EXPECT_EQ(filler.fill(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), filled), 0);
  EXPECT_TRUE(filled.empty());
}

}  // namespace
}  // namespace stairnet
