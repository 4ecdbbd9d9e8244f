// Descriptive statistics for merging many runs: mean, spread, a 95 % confidence interval of
// the mean that is right for a handful of seeds (Student t, not 1.96), quantiles, and the
// quantile band of several time series that end at different times.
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

/// One metric over the runs of a group. Fields a sample is too small for are NaN: all of
/// them for n = 0; stdev and the interval for n = 1.
struct SampleSummary {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
  double mean = kNaN;
  double stdev = kNaN;     ///< sample standard deviation (n - 1)
  double ci95_low = kNaN;  ///< mean -+ t(0.975, n - 1) stdev / sqrt(n)
  double ci95_high = kNaN;
  double min = kNaN;
  double q1 = kNaN;  ///< quantile 0.25 (type 7)
  double median = kNaN;
  double q3 = kNaN;  ///< quantile 0.75 (type 7)
  double max = kNaN;
};

SampleSummary summarise(const std::vector<double>& x);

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
