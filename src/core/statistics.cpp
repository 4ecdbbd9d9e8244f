#include "core/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace covsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of the incomplete beta function (modified Lentz), which converges
// fast for x < (a + 1) / (a + b + 2); the caller uses the symmetry I_x(a, b) = 1 - I_1-x(b, a)
// elsewhere.
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-16;
  auto not_tiny = [](double v) { return std::abs(v) < kTiny ? kTiny : v; };
  double c = 1.0;
  double d = 1.0 / not_tiny(1.0 - (a + b) * x / (a + 1.0));
  double h = d;
  for (int m = 1; m <= 500; ++m) {
    const double two_m = 2.0 * m;
    const double even = m * (b - m) * x / ((a - 1.0 + two_m) * (a + two_m));
    d = 1.0 / not_tiny(1.0 + even * d);
    c = not_tiny(1.0 + even / c);
    h *= d * c;
    const double odd = -(a + m) * (a + b + m) * x / ((a + two_m) * (a + 1.0 + two_m));
    d = 1.0 / not_tiny(1.0 + odd * d);
    c = not_tiny(1.0 + odd / c);
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1.0) < kEps) break;
  }
  return h;
}

// The regularised incomplete beta function I_x(a, b), x in [0, 1].
double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;
}

// P(T > t) for t >= 0, computed directly rather than as 1 - cdf so that small tails keep
// their digits.
double upper_tail(double t, double dof) {
  return 0.5 * incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t));
}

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
  const double tail = upper_tail(std::abs(t), dof);
  return t >= 0.0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double dof) {
  if (p < 0.5) return -student_t_quantile(1.0 - p, dof);
  const double tail = 1.0 - p;
  if (tail >= 0.5) return 0.0;
  double lo = 0.0;
  double hi = 1.0;
  while (upper_tail(hi, dof) > tail) {
    lo = hi;
    hi *= 2.0;
  }
  // Bisection: the tail is monotone, and 200 halvings reach the last bit of any start.
  for (int i = 0; i < 200 && hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (upper_tail(mid, dof) > tail)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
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

SampleSummary summarise(const std::vector<double>& x) {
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
    s.ci95_low = s.mean - half;
    s.ci95_high = s.mean + half;
  }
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
