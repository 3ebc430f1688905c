// Length comparisons by squares (root_compare.hpp) against the square roots themselves: exact
// squares, the floats either side of them, the guard band's edges, NaN and negative limits.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "stairnet/geometry/root_compare.hpp"

namespace stairnet {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(RootCompare, ExactSquaresAndTheirNeighboursCompareAsTheirRoots) {
  // sqrt(4) = 2 exactly: at most 2, not beyond it, beyond the float below 2; the floats around
  // 4 fall in the guard band, where the roots decide.
  EXPECT_TRUE(rootAtMost(4.0f, 2.0f));
  EXPECT_FALSE(rootExceeds(4.0f, 2.0f));
  const float just_below = std::nextafter(2.0f, 0.0f);
  EXPECT_FALSE(rootAtMost(4.0f, just_below));
  EXPECT_TRUE(rootExceeds(4.0f, just_below));
  for (float squared = 3.99f; squared < 4.01f; squared = std::nextafter(squared, 5.0f)) {
    ASSERT_EQ(rootAtMost(squared, 2.0f), std::sqrt(squared) <= 2.0f) << squared;
    ASSERT_EQ(rootExceeds(squared, 2.0f), std::sqrt(squared) > 2.0f) << squared;
  }
}

TEST(RootCompare, FarFromTheLimitTheSquaresDecide) {
  // 0.09 m off a line against a 0.1 m tolerance, 0.11 m against it.
  EXPECT_TRUE(rootAtMost(0.0081f, 0.1f));
  EXPECT_FALSE(rootAtMost(0.0121f, 0.1f));
  EXPECT_TRUE(rootExceeds(0.0121f, 0.1f));
  EXPECT_EQ(compareBySquares(0.0081f, 0.01f), -1);
  EXPECT_EQ(compareBySquares(0.0121f, 0.01f), 1);
  // Within the guard band only the values themselves can tell.
  EXPECT_EQ(compareBySquares(1.0f, 1.00005f), 0);
  EXPECT_EQ(compareBySquares(1.0f, 1.0f), 0);
}

TEST(RootCompare, BelowBySquaresLeavesTheCloseCallsToTheValues) {
  int exact_calls = 0;
  const auto exact = [&] {
    ++exact_calls;
    return true;
  };
  EXPECT_TRUE(belowBySquares(1.0f, 4.0f, exact));
  EXPECT_FALSE(belowBySquares(4.0f, 1.0f, exact));
  EXPECT_EQ(exact_calls, 0);
  EXPECT_TRUE(belowBySquares(4.0f, 4.0f, exact));
  EXPECT_EQ(exact_calls, 1);
}

TEST(RootCompare, NaNAndNegativeLimitsAnswerAsTheRootsDo) {
  EXPECT_FALSE(rootAtMost(kNaN, 1.0f));
  EXPECT_FALSE(rootExceeds(kNaN, 1.0f));
  EXPECT_FALSE(rootAtMost(1.0f, kNaN));
  EXPECT_FALSE(rootExceeds(1.0f, kNaN));
  // A negative limit: no length is at most it, every one exceeds it (0 included).
  EXPECT_FALSE(rootAtMost(0.25f, -0.5f));
  EXPECT_TRUE(rootExceeds(0.25f, -0.5f));
  EXPECT_FALSE(rootAtMost(0.0f, -0.5f));
  EXPECT_TRUE(rootExceeds(0.0f, -0.5f));
  // Zero against zero, and an infinite length.
  EXPECT_TRUE(rootAtMost(0.0f, 0.0f));
  EXPECT_FALSE(rootExceeds(0.0f, 0.0f));
  const float infinity = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(rootAtMost(infinity, 1e30f));
  EXPECT_TRUE(rootExceeds(infinity, 1e30f));
}

TEST(RootCompare, SweepAgreesWithTheRootsAcrossScales) {
  // Lengths from 1 mm to 100 m against limits a little either side of them.
  for (float length = 1e-3f; length < 100.0f; length *= 1.37f) {
    for (const float ratio : {0.5f, 0.9999f, 0.99995f, 1.0f, 1.00001f, 1.0001f, 2.0f}) {
      const float squared = length * length;
      const float limit = length * ratio;
      ASSERT_EQ(rootAtMost(squared, limit), std::sqrt(squared) <= limit) << length << " " << ratio;
      ASSERT_EQ(rootExceeds(squared, limit), std::sqrt(squared) > limit) << length << " " << ratio;
    }
  }
}

}  // namespace
}  // namespace stairnet
