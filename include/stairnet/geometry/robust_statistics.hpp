#pragma once

#include <vector>

namespace stairnet {

// Where a uniformly filled interval starts, from a sample of coordinates inside it: the
// empirical CDF between the low_fraction and high_fraction quantiles, extrapolated linearly to
// zero. Unlike a plain low quantile it has no bias from the sample's density, and it ignores
// up to low_fraction of outliers beyond the edge. `values` is reordered (scratch).
struct EdgeEstimate {
  bool valid = false;
  double edge = 0.0;
  // Width of the quantile band used and the number of samples in it.
  double band = 0.0;
  int band_count = 0;
};
EdgeEstimate lowerEdge(std::vector<float>& values, double low_fraction = 0.01,
                       double high_fraction = 0.04);
// The same for the upper end of the interval.
EdgeEstimate upperEdge(std::vector<float>& values, double low_fraction = 0.01,
                       double high_fraction = 0.04);

// Both edges from one scratch copy (two selections instead of four).
void bothEdges(std::vector<float>& values, EdgeEstimate& lower, EdgeEstimate& upper,
               double low_fraction = 0.01, double high_fraction = 0.04);
// The same with a scratch buffer the caller keeps between calls (the same edges).
void bothEdges(std::vector<float>& values, std::vector<float>& scratch, EdgeEstimate& lower,
               EdgeEstimate& upper, double low_fraction = 0.01, double high_fraction = 0.04);

// Value at quantile q in [0, 1] (nearest rank); `values` is reordered. NaN when empty.
double quantile(std::vector<float>& values, double q);

// The upper median (rank n / 2); `values` is reordered. NaN when empty.
double upperMedian(std::vector<double>& values);

// The standard deviation of normal values from their median absolute deviation about the upper
// median (1.4826 MAD); `values` is reordered and overwritten. 0 when empty.
double madSigma(std::vector<double>& values);

// Median of all pairwise slopes (Theil-Sen) of y over x; NaN with fewer than 2 distinct x.
double theilSenSlope(const std::vector<double>& x, const std::vector<double>& y,
                     std::vector<double>& scratch);

// Best two-class split of 1-D values (Otsu on a histogram of bin_width): the threshold that
// maximises the between-class variance, with the classes' sizes, means and standard deviations.
struct TwoClassSplit {
  bool valid = false;
  double threshold = 0.0;
  int low_count = 0, high_count = 0;
  double low_mean = 0.0, high_mean = 0.0;
  double low_stddev = 0.0, high_stddev = 0.0;
  // Lowest density near the threshold over the lower of the two classes' peak densities (both
  // from the histogram smoothed over smoothing_width): ~0 in an empty gap between clusters,
  // ~1 inside one cluster.
  double valley_ratio = 1.0;

  double separation() const { return high_mean - low_mean; }
  // Separation over the pooled within-class standard deviation (a single uniform interval
  // gives sqrt(12) ~ 3.5, a Gaussian ~ 2.7; two separated clusters far more).
  double bimodality() const;
};
TwoClassSplit otsuSplit(const std::vector<float>& values, double bin_width, double smoothing_width,
                        std::vector<double>& histogram);

}  // namespace stairnet
