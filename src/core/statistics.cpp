#include "covsim/core/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <utility>

namespace covsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The value at `at` of the series interpolated linearly, held constant outside its span;
// `k` is a cursor into s.t that only moves forward, for grids walked in increasing order.
double value_at(const Series& s, double at, std::size_t& k) {
  if (at <= s.t.front()) return s.y.front();
  if (at >= s.t.back()) return s.y.back();
  while (s.t[k + 1] < at) ++k;
  const double span = s.t[k + 1] - s.t[k];
  if (span <= 0.0) return s.y[k + 1];
  const double w = (at - s.t[k]) / span;
  return s.y[k] + w * (s.y[k + 1] - s.y[k]);
}

}  // namespace

double sample_mean(const std::vector<double>& x) {
  if (x.empty()) return kNaN;
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

double sample_std(const std::vector<double>& x) {
  if (x.size() < 2) return kNaN;
  const double m = sample_mean(x);
  double sq = 0.0;
  for (double v : x) sq += (v - m) * (v - m);
  return std::sqrt(sq / static_cast<double>(x.size() - 1));
}

double student_t_cdf(double t, double dof) {
  return boost::math::cdf(boost::math::students_t(dof), t);
}

double student_t_quantile(double p, double dof) {
  return boost::math::quantile(boost::math::students_t(dof), p);
}

double quantile(std::vector<double> x, double q) {
  if (x.empty()) return kNaN;
  std::sort(x.begin(), x.end());
  const double h = q * static_cast<double>(x.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(h));
  if (below + 1 >= x.size()) return x.back();
  return x[below] + (h - static_cast<double>(below)) * (x[below + 1] - x[below]);
}

double median(std::vector<double> x) { return quantile(std::move(x), 0.5); }

MedianInterval median_ci95(std::vector<double> x) {
  MedianInterval ci;
  const std::size_t n = x.size();
  if (n < kMedianIntervalMinN) return ci;
  const boost::math::binomial below(static_cast<double>(n), 0.5);
  // The chance that x_(j) lies above the median is P(B <= j - 1), and as much that x_(n+1-j)
  // lies below it: j grows while both tails together stay within 5 %.
  std::size_t j = 1;
  while (2.0 * boost::math::cdf(below, static_cast<double>(j)) <= 0.05) ++j;
  std::sort(x.begin(), x.end());
  ci.low = x[j - 1];
  ci.high = x[n - j];
  ci.level = 1.0 - 2.0 * boost::math::cdf(below, static_cast<double>(j - 1));
  return ci;
}

SampleSummary summarise(const std::vector<double>& x, ValueRange range) {
  SampleSummary s;
  s.n = x.size();
  if (x.empty()) return s;
  s.mean = sample_mean(x);
  s.min = *std::min_element(x.begin(), x.end());
  s.max = *std::max_element(x.begin(), x.end());
  s.q1 = quantile(x, 0.25);
  s.median = quantile(x, 0.5);
  s.q3 = quantile(x, 0.75);
  if (x.size() >= 2) {
    s.stdev = sample_std(x);
    const double n = static_cast<double>(x.size());
    const double half = student_t_quantile(0.975, n - 1.0) * s.stdev / std::sqrt(n);
    s.mean_ci95_low = std::clamp(s.mean - half, range.low, range.high);
    s.mean_ci95_high = std::clamp(s.mean + half, range.low, range.high);
  }
  s.median_ci95 = median_ci95(x);
  return s;
}

SeriesBand series_band(const std::vector<Series>& series, std::size_t max_points) {
  SeriesBand band;
  if (series.empty()) return band;
  for (const Series& s : series) band.t.insert(band.t.end(), s.t.begin(), s.t.end());
  std::sort(band.t.begin(), band.t.end());
  band.t.erase(std::unique(band.t.begin(), band.t.end()), band.t.end());
  if (band.t.size() > max_points) {
    const double t0 = band.t.front();
    const double t1 = band.t.back();
    band.t.resize(max_points);
    for (std::size_t i = 0; i < max_points; ++i) {
      band.t[i] = t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(max_points - 1);
    }
  }
  std::vector<std::size_t> cursor(series.size(), 0);
  std::vector<double> values(series.size());
  for (double at : band.t) {
    for (std::size_t k = 0; k < series.size(); ++k) values[k] = value_at(series[k], at, cursor[k]);
    std::sort(values.begin(), values.end());
    band.min.push_back(values.front());
    band.q1.push_back(quantile(values, 0.25));
    band.median.push_back(quantile(values, 0.5));
    band.q3.push_back(quantile(values, 0.75));
    band.max.push_back(values.back());
  }
  return band;
}

}  // namespace covsim
