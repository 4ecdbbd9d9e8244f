// wrap_angle: the one angle convention every layer relies on, (-pi, pi].
#include "covsim/core/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace covsim {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

// A uniform double in [lo, hi) from mt19937's raw output (specified by the standard, unlike
// the std distributions), so the samples are the same with every standard library.
double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

TEST(WrapAngle, PiMapsToPi) { EXPECT_EQ(wrap_angle(kPi), kPi); }

TEST(WrapAngle, MinusPiMapsToPi) { EXPECT_EQ(wrap_angle(-kPi), kPi); }

TEST(WrapAngle, OddMultiplesOfPiMapToPi) {
  for (int k : {-7, -5, -3, 3, 5, 7}) EXPECT_NEAR(std::abs(wrap_angle(k * kPi)), kPi, 1e-12) << k;
  for (int k : {-3, -1, 1, 3}) EXPECT_NEAR(wrap_angle(k * kTwoPi), 0.0, 1e-12) << k;
}

TEST(WrapAngle, KnownValues) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(1.0), 1.0);
  EXPECT_DOUBLE_EQ(wrap_angle(-1.0), -1.0);
  EXPECT_NEAR(wrap_angle(1.5 * kPi), -0.5 * kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-1.5 * kPi), 0.5 * kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi - 0.1), kPi - 0.1, 1e-12);
  // Just inside the open end stays negative; just past -pi goes to +pi.
  EXPECT_LT(wrap_angle(-kPi + 1e-9), 0.0);
  EXPECT_GT(wrap_angle(-kPi - 1e-9), 0.0);
}

TEST(WrapAngle, RangeAndMultipleOfTwoPiOnRandomValues) {
  std::mt19937 rng(12345);
  for (int n = 0; n < 20000; ++n) {
    const double a = uniform(rng, -1000.0, 1000.0);
    const double w = wrap_angle(a);
    ASSERT_GT(w, -kPi) << a;
    ASSERT_LE(w, kPi) << a;
    // a - w is an integer multiple of 2 pi.
    const double k = (a - w) / kTwoPi;
    ASSERT_NEAR(k, std::round(k), 1e-9) << a;
  }
}

TEST(WrapAngle, PeriodicOnRandomValues) {
  std::mt19937 rng(777);
  for (int n = 0; n < 20000; ++n) {
    const double a = uniform(rng, -10.0, 10.0);
    const double w = wrap_angle(a);
    if (kPi - std::abs(w) < 1e-6) continue;  // both ends of the range name the same angle
    const int k = static_cast<int>(rng() % 41) - 20;
    ASSERT_NEAR(wrap_angle(a + k * kTwoPi), w, 1e-9) << a << " + " << k << " * 2pi";
  }
}

TEST(WrapAngle, IdempotentInsideRange) {
  std::mt19937 rng(99);
  for (int n = 0; n < 1000; ++n) {
    const double a = uniform(rng, -kPi + 1e-9, kPi);
    EXPECT_DOUBLE_EQ(wrap_angle(a), a);
  }
}

TEST(DomainTest, ContainsAndSize) {
  const Domain d{1.0, 2.0, 4.0, 7.0};
  EXPECT_DOUBLE_EQ(d.width(), 3.0);
  EXPECT_DOUBLE_EQ(d.height(), 5.0);
  EXPECT_TRUE(d.contains({1.0, 2.0}));
  EXPECT_TRUE(d.contains({4.0, 7.0}));
  EXPECT_TRUE(d.contains({2.5, 3.0}));
  EXPECT_FALSE(d.contains({0.99, 3.0}));
  EXPECT_FALSE(d.contains({2.5, 7.01}));
}

}  // namespace
}  // namespace covsim
