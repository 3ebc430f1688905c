#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <random>
#include <vector>

#include "stairnet/geometry/order_statistic.hpp"

namespace stairnet {
namespace {

// The value std::nth_element leaves at k, the reference kthSmallest must match.
float nthElementValue(std::vector<float> values, std::size_t k) {
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

TEST(OrderStatistic, KthSmallestOfAShuffledRangeIsItsKthValue) {
  // 0, 1, ..., 199 shuffled by a step coprime to 200: the k-th smallest is k.
  std::vector<float> values;
  for (int i = 0; i < 200; ++i) values.push_back(static_cast<float>((i * 37) % 200));
  std::vector<float> scratch;
  for (std::size_t k : {0u, 1u, 99u, 100u, 150u, 199u}) {
    std::vector<float> copy = values;
    EXPECT_EQ(kthSmallest(copy.data(), copy.size(), k, scratch), static_cast<float>(k)) << k;
  }
}

TEST(OrderStatistic, KthSmallestCountsRepeatedValuesOnce) {
  // Five 2s among 1 and 3s: ranks 3 to 7 (0-based) are all 2.
  std::vector<float> values = {3, 2, 1, 2, 3, 1, 2, 2, 3, 1, 2, 3};
  std::vector<float> scratch;
  const float expected[] = {1, 1, 1, 2, 2, 2, 2, 2, 3, 3, 3, 3};
  for (std::size_t k = 0; k < values.size(); ++k) {
    std::vector<float> copy = values;
    EXPECT_EQ(kthSmallest(copy.data(), copy.size(), k, scratch), expected[k]) << k;
  }
}

TEST(OrderStatistic, KthSmallestMatchesNthElementOnResidualLikeSamples) {
  // Plane-fit residuals: many near zero, a tail of outliers, some exact ties (quantized
  // depth), at the sizes the fitter uses and around the sort threshold.
  std::mt19937 rng(7);
  std::exponential_distribution<float> near(200.0f);
  std::uniform_real_distribution<float> outlier(0.0f, 0.5f);
  std::uniform_int_distribution<int> tie(0, 9);
  std::vector<float> scratch;
  for (std::size_t size : {1u, 2u, 3u, 15u, 16u, 17u, 33u, 96u, 191u, 192u, 500u}) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<float> values(size);
      for (float& value : values) {
        const int kind = tie(rng);
        value = kind == 0 ? outlier(rng) : kind == 1 ? 0.004f : near(rng);
      }
      for (std::size_t k : {std::size_t{0}, size / 2, size - 1}) {
        std::vector<float> copy = values;
        EXPECT_EQ(kthSmallest(copy.data(), copy.size(), k, scratch), nthElementValue(values, k))
            << "size " << size << " k " << k;
      }
    }
  }
}

TEST(OrderStatistic, KeepBelowKeepsTheSmallerValuesInOrder) {
  std::vector<float> values = {0.5f, 0.1f, 0.7f, 0.2f, 0.3f, 0.9f, 0.3f};
  const std::size_t kept = keepBelow(values.data(), values.size(), 0.3f);
  ASSERT_EQ(kept, 2u);
  EXPECT_EQ(values[0], 0.1f);
  EXPECT_EQ(values[1], 0.2f);
}

}  // namespace
}  // namespace stairnet
