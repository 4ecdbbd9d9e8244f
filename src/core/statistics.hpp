// Descriptive statistics for merging many runs: mean, spread, a 95 % confidence interval of
// the mean that is right for a handful of seeds (Student t, not 1.96) and one of the median
// that assumes no distribution, quantiles, and the quantile band of several time series that
// end at different times.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace covsim {

/// Arithmetic mean; NaN for an empty sample.
double sample_mean(const std::vector<double>& x);

/// Standard deviation with n - 1 in the denominator; NaN for fewer than two values.
double sample_std(const std::vector<double>& x);

/// P(T <= t) for Student's t distribution with dof > 0 degrees of freedom. Throws
/// std::domain_error for dof <= 0.
double student_t_cdf(double t, double dof);

/// The t with P(T <= t) = p, p in (0, 1), for Student's t with dof > 0 degrees of freedom:
/// (0.975, 1) = 12.706..., (0.975, 4) = 2.776..., (0.975, 1e7) = 1.95996... Throws
/// std::domain_error for dof <= 0 or p outside [0, 1], std::overflow_error for p = 0 or 1.
double student_t_quantile(double p, double dof);

/// The q-quantile, q in [0, 1], interpolating linearly between order statistics (Hyndman
/// and Fan's type 7, the default of R and NumPy): quantile({1, 2, 3, 4}, 0.25) = 1.75.
/// NaN for an empty sample.
double quantile(std::vector<double> x, double q);

double median(std::vector<double> x);  ///< quantile(x, 0.5)

/// The values a quantity can take: [0, 1] for a fraction, [0, inf) for a count or a time.
/// An interval of the mean is cut to it: the true mean of such values lies in it, so the
/// cut interval holds it whenever the whole one does, and never names an impossible value.
struct ValueRange {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
};

/// A 95 % confidence interval of the median that assumes only independent draws of one
/// continuous distribution: [x_(j), x_(n+1-j)], the j-th smallest and j-th largest value,
/// for the largest j with 2 P(B <= j - 1) <= 0.05 (B binomial, n trials, 1/2). Its exact
/// confidence `level`, 1 - 2 P(B <= j - 1), is 95 % or more (96.9 % for n = 6); with ties
/// (counts) it is at least that. All NaN for fewer than 6 values: then even [min, max] holds
/// the median with less than 95 % (93.75 % for n = 5).
struct MedianInterval {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double low = kNaN;
  double high = kNaN;
  double level = kNaN;
};

/// The fewest values that have a 95 % interval of the median.
inline constexpr std::size_t kMedianIntervalMinN = 6;

MedianInterval median_ci95(std::vector<double> x);

/// One metric over the runs of a group. Fields a sample is too small for are NaN: all of
/// them for n = 0; stdev and the mean's interval for n = 1; the median's for n < 6.
struct SampleSummary {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
  double mean = kNaN;
  double stdev = kNaN;  ///< sample standard deviation (n - 1)
  /// mean -+ t(0.975, n - 1) stdev / sqrt(n), cut to the ValueRange of the values
  double mean_ci95_low = kNaN;
  double mean_ci95_high = kNaN;
  double min = kNaN;
  double q1 = kNaN;  ///< quantile 0.25 (type 7)
  double median = kNaN;
  double q3 = kNaN;  ///< quantile 0.75 (type 7)
  double max = kNaN;
  MedianInterval median_ci95;  ///< from order statistics, within [min, max]
};

/// The summary of `x`, whose values lie in `range`.
SampleSummary summarise(const std::vector<double>& x, ValueRange range = {});

/// A time series: E(t) of one run, t increasing.
struct Series {
  std::vector<double> t;
  std::vector<double> y;
};

/// Several series on one time grid, with their spread at each time.
struct SeriesBand {
  std::vector<double> t;
  std::vector<double> min, q1, median, q3, max;
};

/// The band of `series` (each non-empty, t increasing) on the union of their times, from
/// the earliest start to the latest end; a union of more than `max_points` (>= 2) times is
/// replaced by `max_points` evenly spaced ones. Each series is interpolated linearly
/// between its samples and held at its first value before its start and at its last after
/// its end: a run that stopped early (covered) keeps its final E, which coverage, only ever
/// accumulating, would not have raised. Empty for no series.
SeriesBand series_band(const std::vector<Series>& series, std::size_t max_points = 2000);

}  // namespace covsim
