// The statistics a report rests on, against values known in closed form or from tables:
// Student t's CDF and quantiles (not the normal 1.96 for small samples), type-7 quantiles,
// the sample summary with its intervals (the mean's cut to what the values can be, the
// median's from order statistics), and the band of series that end at different times.
#include "covsim/core/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace covsim {
namespace {

TEST(Statistics, MeanAndSampleStd) {
  EXPECT_DOUBLE_EQ(sample_mean({2, 4, 4, 4, 5, 5, 7, 9}), 5.0);
  // Sum of squares 32 over n - 1 = 7, not over n = 8 (which gives exactly 2).
  EXPECT_DOUBLE_EQ(sample_std({2, 4, 4, 4, 5, 5, 7, 9}), std::sqrt(32.0 / 7.0));
  EXPECT_TRUE(std::isnan(sample_mean({})));
  EXPECT_TRUE(std::isnan(sample_std({3.0})));
}

TEST(Statistics, StudentCdfMatchesClosedForms) {
  for (double t : {-30.0, -2.5, -0.3, 0.0, 0.7, 1.0, 4.0, 100.0}) {
    // One degree of freedom is the Cauchy distribution; two has an algebraic CDF.
    EXPECT_NEAR(student_t_cdf(t, 1), 0.5 + std::atan(t) / 3.14159265358979323846, 1e-14) << t;
    EXPECT_NEAR(student_t_cdf(t, 2), 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), 1e-14) << t;
  }
  // A huge number of degrees of freedom is the normal distribution.
  EXPECT_NEAR(student_t_cdf(1.959963984540054, 1e7), 0.975, 1e-7);
}

TEST(Statistics, StudentQuantileMatchesClosedFormsAndTables) {
  for (double p : {0.6, 0.9, 0.975, 0.995}) {
    EXPECT_NEAR(student_t_quantile(p, 1), std::tan(3.14159265358979323846 * (p - 0.5)), 1e-10) << p;
    EXPECT_NEAR(student_t_quantile(p, 2), (2 * p - 1) / std::sqrt(2 * p * (1 - p)), 1e-12) << p;
  }
  // The two-sided 95 % column of every t table.
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.302652730, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 3), 3.182446305, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.776445105, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.262157163, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 29), 2.045229642, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 1e7), 1.959963985, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.025, 4), -2.776445105, 1e-9);
  EXPECT_EQ(student_t_quantile(0.5, 3), 0.0);
  // Outside the distribution's domain there is no number to give.
  EXPECT_THROW(student_t_quantile(0.975, 0.0), std::domain_error);
  EXPECT_THROW(student_t_quantile(1.5, 3.0), std::domain_error);
  EXPECT_THROW(student_t_quantile(1.0, 3.0), std::overflow_error);
  EXPECT_THROW(student_t_cdf(1.0, -1.0), std::domain_error);
}

TEST(Statistics, QuantilesInterpolateBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.25), 1.75);  // unsorted input
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(median({7}), 7.0);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(Statistics, SummaryIntervalUsesStudentT) {
  // Five seeds: mean 3, std sqrt(2.5); the half-width is t(0.975, 4) s / sqrt(5), 1.96 would
  // make it 29 % too narrow.
  const SampleSummary s = summarise({1, 2, 3, 4, 5});
  EXPECT_EQ(s.n, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.stdev, std::sqrt(2.5));
  const double half = 2.776445105197793 * std::sqrt(2.5) / std::sqrt(5.0);
  EXPECT_NEAR(s.mean_ci95_low, 3.0 - half, 1e-12);
  EXPECT_NEAR(s.mean_ci95_high, 3.0 + half, 1e-12);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.q1, 2.0);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.q3, 4.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
}

TEST(Statistics, SummaryOfTooSmallSamples) {
  const SampleSummary one = summarise({2.5});
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 2.5);
  EXPECT_DOUBLE_EQ(one.median, 2.5);
  EXPECT_TRUE(std::isnan(one.stdev));
  EXPECT_TRUE(std::isnan(one.mean_ci95_low));
  EXPECT_TRUE(std::isnan(one.mean_ci95_high));
  EXPECT_TRUE(std::isnan(one.median_ci95.low));
  const SampleSummary none = summarise({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.max));
}

TEST(Statistics, MeanIntervalStaysWithinWhatTheValuesCanBe) {
  // Two runs' final E, 0.018 and 1: t(0.975, 1) = 12.7 makes the interval reach far below 0
  // and above 1, which no fraction can be.
  const SampleSummary whole = summarise({0.018, 1.0});
  ASSERT_LT(whole.mean_ci95_low, 0.0);
  ASSERT_GT(whole.mean_ci95_high, 1.0);
  const SampleSummary fraction = summarise({0.018, 1.0}, {0.0, 1.0});
  EXPECT_DOUBLE_EQ(fraction.mean, 0.509);
  EXPECT_EQ(fraction.mean_ci95_low, 0.0);
  EXPECT_EQ(fraction.mean_ci95_high, 1.0);
  // Contacts in six runs: a count is never negative; the upper end is the t interval's.
  const SampleSummary counts = summarise({0, 0, 0, 0, 0, 16}, {0.0});
  const SampleSummary unbounded = summarise({0, 0, 0, 0, 0, 16});
  EXPECT_LT(unbounded.mean_ci95_low, 0.0);
  EXPECT_EQ(counts.mean_ci95_low, 0.0);
  EXPECT_DOUBLE_EQ(counts.mean_ci95_high, unbounded.mean_ci95_high);
  // An interval inside the range is left as it is.
  const SampleSummary inside = summarise({1, 2, 3, 4, 5}, {0.0});
  EXPECT_DOUBLE_EQ(inside.mean_ci95_low, summarise({1, 2, 3, 4, 5}).mean_ci95_low);
}

TEST(Statistics, MedianIntervalFromOrderStatistics) {
  // Five values: even [min, max] misses the median with chance 2 / 2^5 = 6.25 %.
  EXPECT_TRUE(std::isnan(median_ci95({1, 2, 3, 4, 5}).low));
  EXPECT_TRUE(std::isnan(median_ci95({1, 2, 3, 4, 5}).level));
  EXPECT_TRUE(std::isnan(summarise({1, 2, 3, 4, 5}).median_ci95.high));
  // Six: [min, max], missing it with chance 2 / 64.
  const MedianInterval six = median_ci95({6, 1, 5, 2, 4, 3});
  EXPECT_EQ(six.low, 1.0);
  EXPECT_EQ(six.high, 6.0);
  EXPECT_DOUBLE_EQ(six.level, 1.0 - 2.0 / 64.0);
  // Ten: the 2nd and 9th values, 1 - 2 (1 + 10) / 1024; the 3rd and 8th would cover only
  // 1 - 2 (1 + 10 + 45) / 1024 = 89 %.
  const MedianInterval ten = median_ci95({10, 9, 8, 7, 6, 5, 4, 3, 2, 1});
  EXPECT_EQ(ten.low, 2.0);
  EXPECT_EQ(ten.high, 9.0);
  EXPECT_DOUBLE_EQ(ten.level, 1.0 - 22.0 / 1024.0);
  // Twenty: the 6th and 15th, as in the tables (Conover, Practical Nonparametric Statistics).
  std::vector<double> twenty;
  for (int i = 20; i >= 1; --i) twenty.push_back(i * 0.5);
  const MedianInterval t = median_ci95(twenty);
  EXPECT_EQ(t.low, 3.0);
  EXPECT_EQ(t.high, 7.5);
  EXPECT_NEAR(t.level, 1.0 - 2.0 * 21700.0 / 1048576.0, 1e-12);
  // Thirty seeds, the README's full comparison: the 10th and 21st.
  std::vector<double> thirty;
  for (int i = 1; i <= 30; ++i) thirty.push_back(i);
  const MedianInterval th = median_ci95(thirty);
  EXPECT_EQ(th.low, 10.0);
  EXPECT_EQ(th.high, 21.0);
  EXPECT_GE(th.level, 0.95);
  // Counts with ties stay among the values.
  const SampleSummary contacts = summarise({0, 0, 0, 0, 1, 7}, {0.0});
  EXPECT_EQ(contacts.median_ci95.low, 0.0);
  EXPECT_EQ(contacts.median_ci95.high, 7.0);
}

TEST(Statistics, BandOfSeriesEndingAtDifferentTimes) {
  // b is sampled off a's grid and ends first; c is flat.
  const Series a{{0, 1, 2, 3}, {1.0, 0.6, 0.2, 0.0}};
  const Series b{{0, 0.5, 1.5}, {1.0, 0.5, 0.1}};
  const Series c{{0, 3}, {0.8, 0.8}};
  const SeriesBand band = series_band({a, b, c});
  ASSERT_EQ(band.t, (std::vector<double>{0, 0.5, 1, 1.5, 2, 3}));
  // t = 1: a = 0.6, b halfway from 0.5 to 0.1 = 0.3, c = 0.8.
  EXPECT_DOUBLE_EQ(band.min[2], 0.3);
  EXPECT_DOUBLE_EQ(band.median[2], 0.6);
  EXPECT_DOUBLE_EQ(band.max[2], 0.8);
  EXPECT_DOUBLE_EQ(band.q1[2], 0.45);
  EXPECT_DOUBLE_EQ(band.q3[2], 0.7);
  // t = 3: b has ended and holds its last value 0.1.
  EXPECT_DOUBLE_EQ(band.min[5], 0.0);
  EXPECT_DOUBLE_EQ(band.median[5], 0.1);
  EXPECT_DOUBLE_EQ(band.max[5], 0.8);
  // t = 0.5: a interpolated to 0.8.
  EXPECT_DOUBLE_EQ(band.median[1], 0.8);
  EXPECT_TRUE(series_band({}).t.empty());
}

TEST(Statistics, BandThinsALongUnionToEvenlySpacedTimes) {
  Series a;
  for (int i = 0; i <= 1000; ++i) {
    a.t.push_back(i * 0.01);
    a.y.push_back(1.0 - i * 0.001);
  }
  const SeriesBand band = series_band({a}, 11);
  ASSERT_EQ(band.t.size(), 11u);
  EXPECT_DOUBLE_EQ(band.t.front(), 0.0);
  EXPECT_DOUBLE_EQ(band.t.back(), 10.0);
  EXPECT_NEAR(band.t[3], 3.0, 1e-12);
  EXPECT_NEAR(band.median[3], 0.7, 1e-12);
}

}  // namespace
}  // namespace covsim
