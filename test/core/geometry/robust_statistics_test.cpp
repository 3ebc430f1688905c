#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "stairnet/geometry/robust_statistics.hpp"

namespace stairnet {
namespace {

// 0.5, 1.5, ..., 99.5: an evenly filled interval [0, 100] (one sample per unit, each at the
// middle of its unit), shuffled so that the selections cannot rely on sorted input.
std::vector<float> filledInterval() {
  std::vector<float> values;
  for (int i = 0; i < 100; ++i) values.push_back(static_cast<float>((i * 37) % 100) + 0.5f);
  return values;
}

TEST(RobustStatistics, LowerEdgeExtrapolatesTheQuantileBandToTheIntervalStart) {
  // Ranks floor(0.01 * 100) = 1 and floor(0.04 * 100) = 4 are 1.5 and 4.5: one unit per sample,
  // and rank 1 sits 1.5 samples inside the edge, so the edge is 1.5 - 1.5 = 0.
  std::vector<float> values = filledInterval();
  const EdgeEstimate edge = lowerEdge(values);
  ASSERT_TRUE(edge.valid);
  EXPECT_NEAR(edge.edge, 0.0, 1e-9);
  EXPECT_NEAR(edge.band, 3.0, 1e-9);
  EXPECT_EQ(edge.band_count, 3);
}

TEST(RobustStatistics, UpperEdgeMirrorsTheLowerAndLeavesTheValues) {
  std::vector<float> values = filledInterval();
  const EdgeEstimate edge = upperEdge(values);
  ASSERT_TRUE(edge.valid);
  EXPECT_NEAR(edge.edge, 100.0, 1e-9);
  EXPECT_NEAR(edge.band, 3.0, 1e-9);
  // Negated and restored: the same multiset of values.
  double sum = 0.0;
  for (float v : values) sum += v;
  EXPECT_DOUBLE_EQ(sum, 5000.0);
}

TEST(RobustStatistics, BothEdgesAgreeWithTheSeparateEstimates) {
  std::vector<float> values = filledInterval();
  EdgeEstimate lower, upper;
  bothEdges(values, lower, upper);
  ASSERT_TRUE(lower.valid);
  ASSERT_TRUE(upper.valid);
  EXPECT_NEAR(lower.edge, 0.0, 1e-9);
  EXPECT_NEAR(upper.edge, 100.0, 1e-9);
  EXPECT_EQ(lower.band_count, 3);
  EXPECT_EQ(upper.band_count, 3);
}

TEST(RobustStatistics, EdgeOfAShiftedAndScaledIntervalFollowsIt) {
  // 2 + 0.5 * (0.5 ... 99.5): the interval [2, 52].
  std::vector<float> values = filledInterval();
  for (float& v : values) v = 2.0f + 0.5f * v;
  EdgeEstimate lower, upper;
  bothEdges(values, lower, upper);
  EXPECT_NEAR(lower.edge, 2.0, 1e-6);
  EXPECT_NEAR(upper.edge, 52.0, 1e-6);
  EXPECT_NEAR(lower.band, 1.5, 1e-6);
}

// bothEdges from the fully sorted values, as its formula reads.
void sortedEdges(std::vector<float> values, EdgeEstimate& lower, EdgeEstimate& upper) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  const auto r1 = static_cast<std::size_t>(std::floor(0.01 * static_cast<double>(n)));
  const std::size_t r2 = std::max(static_cast<std::size_t>(std::floor(0.04 * n)), r1 + 1);
  const double low_a = values[r1], low_b = values[r2];
  const double high_a = values[n - 1 - r1], high_b = values[n - 1 - r2];
  const double gap = static_cast<double>(r2 - r1);
  lower.edge = low_a - (low_b - low_a) / gap * (static_cast<double>(r1) + 0.5);
  lower.band = low_b - low_a;
  upper.edge = high_a + (high_a - high_b) / gap * (static_cast<double>(r1) + 0.5);
  upper.band = high_a - high_b;
}

TEST(RobustStatistics, BothEdgesSelectExactlyTheSortedRanks) {
  // Uneven samples with repeated values, a far outlier cluster and a constant run with a few
  // values below it: each edge equals the one from the sorted values, bit for bit.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(-3.0f, 5.0f);
  std::vector<std::vector<float>> cases(4);
  for (int i = 0; i < 3000; ++i) cases[0].push_back(uniform(rng));
  for (int i = 0; i < 500; ++i) cases[1].push_back(std::round(uniform(rng) * 4.0f) / 4.0f);
  for (int i = 0; i < 800; ++i) cases[2].push_back(i < 790 ? 1.0f + 1e-4f * uniform(rng) : 1e4f);
  cases[3].assign(64, 2.5f);
  for (int i = 0; i < 9; ++i) cases[3][static_cast<std::size_t>(i * 7)] = -1.0f * i;
  // Large enough for the selection among the tails: image-ordered rows (a period of 31 values)
  // with a slope, and a descending run with a lone outlier at each end.
  cases.resize(6);
  for (int i = 0; i < 4000; ++i) cases[4].push_back(0.01f * (i % 31) + 1e-5f * (i / 31));
  for (int i = 0; i < 2000; ++i) cases[5].push_back(-0.5f * i);
  cases[5].front() = 1e6f;
  cases[5].back() = -1e6f;
  // The tails' buffer a caller keeps, reused across the cases' sizes.
  std::vector<float> tails;
  for (const std::vector<float>& values : cases) {
    EdgeEstimate expected_lower, expected_upper, lower, upper, kept_lower, kept_upper;
    sortedEdges(values, expected_lower, expected_upper);
    std::vector<float> scratch = values;
    bothEdges(scratch, lower, upper);
    ASSERT_TRUE(lower.valid && upper.valid);
    EXPECT_EQ(lower.edge, expected_lower.edge) << values.size();
    EXPECT_EQ(lower.band, expected_lower.band) << values.size();
    EXPECT_EQ(upper.edge, expected_upper.edge) << values.size();
    EXPECT_EQ(upper.band, expected_upper.band) << values.size();
    scratch = values;
    bothEdges(scratch, tails, kept_lower, kept_upper);
    EXPECT_EQ(kept_lower.edge, expected_lower.edge) << values.size();
    EXPECT_EQ(kept_upper.edge, expected_upper.edge) << values.size();
  }
}

TEST(RobustStatistics, EdgesNeedEnoughSamples) {
  std::vector<float> three = {1.0f, 2.0f, 3.0f};
  EXPECT_FALSE(lowerEdge(three).valid);
  EXPECT_FALSE(upperEdge(three).valid);
  // bothEdges needs eight: two bands that do not overlap.
  std::vector<float> seven = {1, 2, 3, 4, 5, 6, 7};
  EdgeEstimate lower, upper;
  bothEdges(seven, lower, upper);
  EXPECT_FALSE(lower.valid);
  EXPECT_FALSE(upper.valid);
}

TEST(RobustStatistics, QuantileTakesTheNearestRankBelow) {
  std::vector<float> values = {5.0f, 1.0f, 4.0f, 2.0f, 3.0f};
  EXPECT_DOUBLE_EQ(quantile(values, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(values, 0.5), 3.0);   // rank floor(2.5) = 2
  EXPECT_DOUBLE_EQ(quantile(values, 0.39), 2.0);  // rank floor(1.95) = 1
  EXPECT_DOUBLE_EQ(quantile(values, 1.0), 5.0);   // clamped to the last rank
  std::vector<float> empty;
  EXPECT_TRUE(std::isnan(quantile(empty, 0.5)));
}

TEST(RobustStatistics, TheilSenSlopeIgnoresAnOutlier) {
  // y = 2x + 1 with y(4) = 100: the ten pairwise slopes are six 2s and 24.75, 32.3, 47.5, 93;
  // the median (rank 5) is 2.
  const std::vector<double> x = {0, 1, 2, 3, 4};
  const std::vector<double> y = {1, 3, 5, 7, 100};
  std::vector<double> scratch;
  EXPECT_DOUBLE_EQ(theilSenSlope(x, y, scratch), 2.0);
  EXPECT_EQ(scratch.size(), 10u);
}

TEST(RobustStatistics, TheilSenSlopeNeedsTwoDistinctX) {
  std::vector<double> scratch;
  EXPECT_TRUE(std::isnan(theilSenSlope({1.0, 1.0, 1.0}, {0.0, 1.0, 2.0}, scratch)));
  EXPECT_TRUE(std::isnan(theilSenSlope({1.0}, {0.0}, scratch)));
}

TEST(RobustStatistics, OtsuSplitsTwoClustersInTheirGap) {
  // 50 values at 1 and 50 at 3, bins of 1/8: 17 bins, every cut between them scores alike and
  // the first (after bin 0) wins, so the threshold is 1 + 1/8.
  std::vector<float> values(50, 1.0f);
  values.insert(values.end(), 50, 3.0f);
  std::vector<double> histogram;
  const TwoClassSplit split = otsuSplit(values, 0.125, 0.25, histogram);
  ASSERT_TRUE(split.valid);
  EXPECT_DOUBLE_EQ(split.threshold, 1.125);
  EXPECT_EQ(split.low_count, 50);
  EXPECT_EQ(split.high_count, 50);
  EXPECT_DOUBLE_EQ(split.low_mean, 1.0);
  EXPECT_DOUBLE_EQ(split.high_mean, 3.0);
  EXPECT_DOUBLE_EQ(split.separation(), 2.0);
  // Empty bins beside the cut: the valley is empty.
  EXPECT_DOUBLE_EQ(split.valley_ratio, 0.0);
  EXPECT_TRUE(std::isinf(split.bimodality()));
}

TEST(RobustStatistics, OtsuOnOneUniformIntervalHasNoValleyAndBimodalitySqrt12) {
  // Split in the middle, each half is uniform over L/2: stddev (L/2)/sqrt(12), separation L/2.
  std::vector<float> values;
  for (int i = 0; i < 1024; ++i) values.push_back((i + 0.5f) / 1024.0f);
  std::vector<double> histogram;
  const TwoClassSplit split = otsuSplit(values, 1.0 / 64.0, 1.0 / 16.0, histogram);
  ASSERT_TRUE(split.valid);
  EXPECT_NEAR(split.threshold, 0.5, 1.0 / 64.0);
  EXPECT_NEAR(split.bimodality(), std::sqrt(12.0), 0.05);
  EXPECT_GT(split.valley_ratio, 0.9);
}

TEST(RobustStatistics, OtsuNeedsASpreadAndAPositiveBinWidth) {
  std::vector<double> histogram;
  EXPECT_FALSE(otsuSplit({2.0f, 2.0f, 2.0f}, 0.1, 0.2, histogram).valid);
  EXPECT_FALSE(otsuSplit({1.0f}, 0.1, 0.2, histogram).valid);
  EXPECT_FALSE(otsuSplit({1.0f, 2.0f}, 0.0, 0.2, histogram).valid);
}

TEST(RobustStatistics, BimodalityIsSeparationOverPooledStddev) {
  TwoClassSplit split;
  split.low_count = 2;
  split.high_count = 6;
  split.low_mean = 0.0;
  split.high_mean = 4.0;
  split.low_stddev = 1.0;
  split.high_stddev = 3.0;
  // Pooled: sqrt((2 * 1 + 6 * 9) / 8) = sqrt(7).
  EXPECT_DOUBLE_EQ(split.bimodality(), 4.0 / std::sqrt(7.0));
  EXPECT_DOUBLE_EQ(TwoClassSplit().bimodality(), 0.0);
}

}  // namespace
}  // namespace stairnet

TEST(UpperMedian, TakesRankHalfOfTheValuesAndNanWhenEmpty) {
  std::vector<double> odd = {5.0, 1.0, 3.0};
  EXPECT_DOUBLE_EQ(stairnet::upperMedian(odd), 3.0);
  std::vector<double> even = {4.0, 1.0, 3.0, 2.0};  // ranks 0..3: rank 2 is 3
  EXPECT_DOUBLE_EQ(stairnet::upperMedian(even), 3.0);
  std::vector<double> empty;
  EXPECT_TRUE(std::isnan(stairnet::upperMedian(empty)));
}

TEST(MadSigma, ScalesTheMedianAbsoluteDeviationAboutTheUpperMedian) {
  // Upper median 4; deviations {3, 1, 1, 0, 5}: their upper median 1, times 1.4826.
  std::vector<double> values = {1.0, 5.0, 3.0, 4.0, 9.0};
  EXPECT_DOUBLE_EQ(stairnet::madSigma(values), 1.4826);
  // Two values: the upper one is the median, deviations {0, d}, upper median d.
  std::vector<double> two = {0.01, 0.04};
  EXPECT_NEAR(stairnet::madSigma(two), 1.4826 * 0.03, 1e-15);
  std::vector<double> empty;
  EXPECT_EQ(stairnet::madSigma(empty), 0.0);
}
