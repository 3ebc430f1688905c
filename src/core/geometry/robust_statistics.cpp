#include "stairnet/geometry/robust_statistics.hpp"
#include "stairnet/geometry/order_statistic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace stairnet {
namespace {

std::size_t rankOf(std::size_t count, double fraction) {
  const double rank = std::floor(fraction * static_cast<double>(count));
  return std::min(count - 1, static_cast<std::size_t>(std::max(0.0, rank)));
}

// Ranks low <= high of the two quantiles, as values.
void twoQuantiles(std::vector<float>& values, double low_fraction, double high_fraction,
                  std::size_t& low_rank, std::size_t& high_rank, float& low, float& high) {
  const std::size_t n = values.size();
  low_rank = rankOf(n, low_fraction);
  high_rank = std::max(rankOf(n, high_fraction), std::min(n - 1, low_rank + 1));
  const auto high_it = values.begin() + static_cast<std::ptrdiff_t>(high_rank);
  std::nth_element(values.begin(), high_it, values.end());
  high = *high_it;
  const auto low_it = values.begin() + static_cast<std::ptrdiff_t>(low_rank);
  std::nth_element(values.begin(), low_it, high_it);
  low = *low_it;
}

// Two ranks r1 < r2 of a tail's values (no NaN): the values and `scratch` (room for twice
// their count) are overwritten.
void twoRanks(float* tail, std::size_t count, std::size_t r1, std::size_t r2, float* scratch,
              float& at_r1, float& at_r2) {
  std::copy(tail, tail + count, scratch);
  at_r2 = kthSmallest(scratch, count, r2, scratch + count);
  at_r1 = kthSmallest(tail, count, r1, scratch);
}

// The values of ranks r1 < r2 and of the mirrored ranks n-1-r2 < n-1-r1 (ranked[0..3] in that
// order), as nth_element would put them in place, selecting among the tails only: a sample's
// quantiles bound the tails, one partition moves the values beyond the bounds to the ends, and
// the selections run on those few percent. Every value is compared exactly, so the ranks'
// values are the same. False (values only permuted) when the sample's bounds hold too few
// values: the caller selects on all. After a success the values are overwritten.
bool selectTails(std::vector<float>& values, std::size_t r1, std::size_t r2,
                 std::vector<float>& scratch, float ranked[4]) {
  constexpr std::size_t kMinValues = 512;
  constexpr std::size_t kSample = 128;
  const std::size_t n = values.size();
  if (n < kMinValues) return false;
  // The bounds' sample rank: the tail's expected share of the sample plus three of its sigmas.
  const double share = static_cast<double>(r2 + 1) / static_cast<double>(n);
  const double expected = share * kSample;
  const auto bound_rank =
      static_cast<std::size_t>(expected + 3.0 * std::sqrt(expected * (1.0 - share)) + 1.0);
  if (bound_rank >= kSample / 2) return false;
  // Positions spread by the golden ratio (a Weyl sequence), not evenly: values in image order
  // repeat with every row, and an even spacing can meet the same column each time.
  float sample[kSample];
  std::uint64_t weyl = 0;
  for (std::size_t i = 0; i < kSample; ++i) {
    weyl += 0x9E3779B97F4A7C15ull;
    sample[i] = values[static_cast<std::size_t>(((weyl >> 32) * n) >> 32)];
  }
  std::nth_element(sample, sample + bound_rank, sample + kSample);
  const float low_bound = sample[bound_rank];
  std::nth_element(sample + bound_rank + 1, sample + (kSample - 1 - bound_rank), sample + kSample);
  const float high_bound = sample[kSample - 1 - bound_rank];
  if (!(low_bound < high_bound)) return false;
  // [0, low_end) <= low_bound < [low_end, high_begin) < high_bound <= [high_begin, n).
  const auto low_end =
      std::partition(values.begin(), values.end(), [low_bound](float v) { return v <= low_bound; });
  const auto high_begin =
      std::partition(low_end, values.end(), [high_bound](float v) { return !(v >= high_bound); });
  const auto low_count = static_cast<std::size_t>(low_end - values.begin());
  const auto high_count = static_cast<std::size_t>(values.end() - high_begin);
  // The ranks up to r2 lie among the values <= low_bound when more than r2 are (the mirrored
  // ones likewise). NaN, on neither side of a bound, stays in the middle.
  if (low_count <= r2 || high_count <= r2) return false;
  // The tails hold no NaN: the branch-free selection sees the order nth_element does.
  const std::size_t high_start = n - high_count;
  if (scratch.size() < 2 * std::max(low_count, high_count)) {
    scratch.resize(2 * std::max(low_count, high_count));
  }
  twoRanks(values.data(), low_count, r1, r2, scratch.data(), ranked[0], ranked[1]);
  twoRanks(values.data() + high_start, high_count, n - 1 - r2 - high_start, n - 1 - r1 - high_start,
           scratch.data(), ranked[2], ranked[3]);
  return true;
}

}  // namespace

EdgeEstimate lowerEdge(std::vector<float>& values, double low_fraction, double high_fraction) {
  EdgeEstimate result;
  if (values.size() < 4) return result;
  std::size_t low_rank = 0, high_rank = 0;
  float low = 0.0f, high = 0.0f;
  twoQuantiles(values, low_fraction, high_fraction, low_rank, high_rank, low, high);
  // The CDF rises (high_rank - low_rank) samples over [low, high]; it reaches zero this far
  // below `low` when the density is constant near the edge. Ranks count from 0, so the first
  // sample (rank 0) sits half a sample spacing inside the edge.
  const double per_sample = (high - low) / static_cast<double>(high_rank - low_rank);
  result.edge = low - per_sample * (static_cast<double>(low_rank) + 0.5);
  result.band = high - low;
  result.band_count = static_cast<int>(high_rank - low_rank);
  result.valid = true;
  return result;
}

EdgeEstimate upperEdge(std::vector<float>& values, double low_fraction, double high_fraction) {
  for (float& v : values) v = -v;
  EdgeEstimate result = lowerEdge(values, low_fraction, high_fraction);
  for (float& v : values) v = -v;
  result.edge = -result.edge;
  return result;
}

void bothEdges(std::vector<float>& values, EdgeEstimate& lower, EdgeEstimate& upper,
               double low_fraction, double high_fraction) {
  std::vector<float> scratch;
  bothEdges(values, scratch, lower, upper, low_fraction, high_fraction);
}

void bothEdges(std::vector<float>& values, std::vector<float>& scratch, EdgeEstimate& lower,
               EdgeEstimate& upper, double low_fraction, double high_fraction) {
  lower = EdgeEstimate();
  upper = EdgeEstimate();
  const std::size_t n = values.size();
  if (n < 8) return;
  const auto at = [&](std::size_t rank) {
    return values.begin() + static_cast<std::ptrdiff_t>(rank);
  };
  const std::size_t r1 = rankOf(n, low_fraction);
  const std::size_t r2 = std::max(rankOf(n, high_fraction), r1 + 1);
  const std::size_t u1 = n - 1 - r1;  // mirrored ranks from the top
  const std::size_t u2 = n - 1 - r2;
  if (!(r2 < u2)) return;
  // ranked: the values of ranks r1, r2, u2 and u1.
  float ranked[4];
  if (!selectTails(values, r1, r2, scratch, ranked)) {
    // Partition into [0, r2) <= v[r2] <= ... <= v[u2] <= (u2, n).
    std::nth_element(values.begin(), at(r2), values.end());
    std::nth_element(at(r2 + 1), at(u2), values.end());
    std::nth_element(values.begin(), at(r1), at(r2));
    std::nth_element(at(u2 + 1), at(u1), values.end());
    ranked[0] = values[r1];
    ranked[1] = values[r2];
    ranked[2] = values[u2];
    ranked[3] = values[u1];
  }
  const double low_a = ranked[0], low_b = ranked[1];
  const double high_a = ranked[3], high_b = ranked[2];
  const double gap = static_cast<double>(r2 - r1);
  lower.edge = low_a - (low_b - low_a) / gap * (static_cast<double>(r1) + 0.5);
  lower.band = low_b - low_a;
  lower.band_count = static_cast<int>(r2 - r1);
  lower.valid = true;
  upper.edge = high_a + (high_a - high_b) / gap * (static_cast<double>(r1) + 0.5);
  upper.band = high_a - high_b;
  upper.band_count = static_cast<int>(r2 - r1);
  upper.valid = true;
}

double quantile(std::vector<float>& values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto it = values.begin() + static_cast<std::ptrdiff_t>(rankOf(values.size(), q));
  std::nth_element(values.begin(), it, values.end());
  return *it;
}

double theilSenSlope(const std::vector<double>& x, const std::vector<double>& y,
                     std::vector<double>& scratch) {
  scratch.clear();
  const std::size_t n = std::min(x.size(), y.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = x[j] - x[i];
      if (std::abs(dx) > 1e-9) scratch.push_back((y[j] - y[i]) / dx);
    }
  }
  if (scratch.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
  std::nth_element(scratch.begin(), mid, scratch.end());
  return *mid;
}

double TwoClassSplit::bimodality() const {
  const int n = low_count + high_count;
  if (n == 0) return 0.0;
  const double pooled =
      std::sqrt((low_count * low_stddev * low_stddev + high_count * high_stddev * high_stddev) / n);
  return pooled > 0.0 ? separation() / pooled : std::numeric_limits<double>::infinity();
}

TwoClassSplit otsuSplit(const std::vector<float>& values, double bin_width, double smoothing_width,
                        std::vector<double>& histogram) {
  TwoClassSplit split;
  if (values.size() < 2 || !(bin_width > 0.0)) return split;
  const auto [min_it, max_it] = std::minmax_element(values.begin(), values.end());
  const double lo = *min_it;
  const double range = *max_it - lo;
  if (!(range > 0.0)) return split;
  // A few thousand bins at most: the split only needs to land in the gap between clusters.
  const double width = std::max(bin_width, range / 4096.0);
  const auto bins = static_cast<std::size_t>(range / width) + 1;
  histogram.assign(bins, 0.0);
  for (float v : values) histogram[static_cast<std::size_t>((v - lo) / width)] += 1.0;

  // Otsu: maximise w0 w1 (m0 - m1)^2 over the cut after each bin.
  double total = 0.0, total_sum = 0.0;
  for (std::size_t b = 0; b < bins; ++b) {
    total += histogram[b];
    total_sum += histogram[b] * static_cast<double>(b);
  }
  double w0 = 0.0, sum0 = 0.0, best_score = -1.0;
  std::size_t best_cut = 0;
  for (std::size_t b = 0; b + 1 < bins; ++b) {
    w0 += histogram[b];
    sum0 += histogram[b] * static_cast<double>(b);
    const double w1 = total - w0;
    if (w0 == 0.0 || w1 == 0.0) continue;
    const double m0 = sum0 / w0;
    const double m1 = (total_sum - sum0) / w1;
    const double score = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (score > best_score) {
      best_score = score;
      best_cut = b;
    }
  }
  if (best_score < 0.0) return split;
  split.threshold = lo + static_cast<double>(best_cut + 1) * width;

  // Valley test on the box-smoothed histogram (prefix sums; the histogram holds them after).
  const auto half = static_cast<std::ptrdiff_t>(std::max(1.0, 0.5 * smoothing_width / width));
  for (std::size_t b = 1; b < bins; ++b) histogram[b] += histogram[b - 1];
  const auto smoothed = [&](std::ptrdiff_t b) {
    const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(bins) - 1;
    const std::ptrdiff_t hi = std::min(last, b + half);
    const std::ptrdiff_t lo_bin = b - half - 1;
    const double upper = histogram[static_cast<std::size_t>(hi)];
    const double lower = lo_bin >= 0 ? histogram[static_cast<std::size_t>(lo_bin)] : 0.0;
    return (upper - lower) / static_cast<double>(2 * half + 1);
  };
  const auto cut = static_cast<std::ptrdiff_t>(best_cut);
  double valley = std::numeric_limits<double>::infinity();
  for (std::ptrdiff_t b = std::max<std::ptrdiff_t>(0, cut - half);
       b <= std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(bins) - 1, cut + 1 + half); ++b) {
    valley = std::min(valley, smoothed(b));
  }
  double low_peak = 0.0, high_peak = 0.0;
  for (std::ptrdiff_t b = 0; b < static_cast<std::ptrdiff_t>(bins); ++b) {
    (b <= cut ? low_peak : high_peak) = std::max(b <= cut ? low_peak : high_peak, smoothed(b));
  }
  const double lower_peak = std::min(low_peak, high_peak);
  split.valley_ratio = lower_peak > 0.0 ? valley / lower_peak : 1.0;

  double sum[2] = {0.0, 0.0}, sum_sq[2] = {0.0, 0.0};
  int count[2] = {0, 0};
  for (float v : values) {
    const int side = v >= split.threshold ? 1 : 0;
    const double d = v - lo;  // centred on lo for numerical range
    sum[side] += d;
    sum_sq[side] += d * d;
    ++count[side];
  }
  if (count[0] == 0 || count[1] == 0) return split;
  const auto stats = [&](int side, double& mean, double& stddev) {
    const double m = sum[side] / count[side];
    mean = lo + m;
    stddev = std::sqrt(std::max(0.0, sum_sq[side] / count[side] - m * m));
  };
  split.low_count = count[0];
  split.high_count = count[1];
  stats(0, split.low_mean, split.low_stddev);
  stats(1, split.high_mean, split.high_stddev);
  split.valid = true;
  return split;
}

double upperMedian(std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

double madSigma(std::vector<double>& values) {
  if (values.empty()) return 0.0;
  const double middle = upperMedian(values);
  for (double& value : values) value = std::abs(value - middle);
  return 1.4826 * upperMedian(values);
}

}  // namespace stairnet
