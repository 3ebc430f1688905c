// hasDepth against the conversion it stands for: isValidDepth(depthValueMetres(pixel)).

#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "stairnet/depth_pixel.hpp"

namespace stairnet {
namespace {

TEST(DepthPixel, HasDepthAgreesWithTheConversionForEveryMillimetreValue) {
  for (int value = 0; value <= 65535; ++value) {
    const auto millimetres = static_cast<std::uint16_t>(value);
    ASSERT_EQ(hasDepth(millimetres), isValidDepth(depthValueMetres(millimetres))) << value;
  }
  EXPECT_FALSE(hasDepth(std::uint16_t{0}));
  EXPECT_TRUE(hasDepth(std::uint16_t{1}));
}

TEST(DepthPixel, HasDepthOfMetresRejectsZeroNegativeNaNAndInfinity) {
  EXPECT_TRUE(hasDepth(1.5f));
  EXPECT_TRUE(hasDepth(std::numeric_limits<float>::denorm_min()));
  EXPECT_FALSE(hasDepth(0.0f));
  EXPECT_FALSE(hasDepth(-0.0f));
  EXPECT_FALSE(hasDepth(-1.0f));
  EXPECT_FALSE(hasDepth(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(hasDepth(std::numeric_limits<float>::infinity()));
}

}  // namespace
}  // namespace stairnet
