// Pairwise avoidance functions (spec section 3): v, V, Omega, w, dw/dphi, sigma, A, the
// bearing and the gain bound (27a).
#include "covsim/core/avoidance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace covsim {
namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

const AvoidanceParams kAp{};  // r 3, R_d 6, alpha pi/6, beta pi/12
const PairRadii kPr{3.0, 6.0};

TEST(AvoidanceV, ZeroAtAndBeyondDetectionRadius) {
  for (double d : {6.0, 6.0001, 7.0, 10.0, 1e6}) {
    EXPECT_EQ(avoidance_v(kPr, d), 0.0) << d;
    EXPECT_EQ(avoidance_V(kPr, d), 0.0) << d;
    EXPECT_EQ(avoidance_Omega(kPr, d), 0.0) << d;
  }
}

TEST(AvoidanceV, PositiveBetweenRadiiAndKnownValue) {
  for (double d = 3.001; d < 5.999; d += 0.01) {
    EXPECT_GT(avoidance_v(kPr, d), 0.0) << d;
    EXPECT_GT(avoidance_V(kPr, d), 0.0) << d;
    EXPECT_LE(avoidance_V(kPr, d), 1.0) << d;
    // Nearer r than about 3.58, v > 37 and 1 - exp(-v) rounds to exactly 1 in double.
    if (d > 3.7) {
      EXPECT_LT(avoidance_V(kPr, d), 1.0) << d;
    }
  }
  // d = 4.5: (20.25 - 36)/(20.25 - 9) = -1.4, v = 1.96.
  EXPECT_NEAR(avoidance_v(kPr, 4.5), 1.96, 1e-12);
  EXPECT_NEAR(avoidance_V(kPr, 4.5), 1.0 - std::exp(-1.96), 1e-12);
}

TEST(AvoidanceV, DecreasesWithDistanceAndTendsToOneAtSafetyRadius) {
  double prev = avoidance_V(kPr, 3.0 + 1e-9);
  EXPECT_GT(prev, 1.0 - 1e-9);
  for (double d = 3.01; d < 6.0; d += 0.01) {
    const double V = avoidance_V(kPr, d);
    EXPECT_LE(V, prev) << d;
    prev = V;
  }
  EXPECT_GT(avoidance_V(kPr, 3.0 + 1e-3), 0.999);
  EXPECT_GT(avoidance_V(kPr, 3.0 + 1e-6), 1.0 - 1e-12);
  // At and inside r the barrier is infinite.
  EXPECT_TRUE(std::isinf(avoidance_v(kPr, 3.0)));
  EXPECT_TRUE(std::isinf(avoidance_v(kPr, 1.0)));
  EXPECT_EQ(avoidance_V(kPr, 2.0), 1.0);
}

TEST(AvoidanceOmega, MatchesFiniteDifferencesOfV) {
  std::mt19937 rng(31);
  int checked = 0;
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector2d pj(uniform(rng, -5, 5), uniform(rng, -5, 5));
    const double d = uniform(rng, 3.2, 5.98);
    const double ang = uniform(rng, -kPi, kPi);
    const Eigen::Vector2d pi = pj + d * Eigen::Vector2d(std::cos(ang), std::sin(ang));
    const Eigen::Vector2d p_ij = pi - pj;
    const double Om = avoidance_Omega(kPr, d);
    EXPECT_LT(Om, 0.0);  // v falls as the pair separates
    const double h = 1e-6;
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d dp = Eigen::Vector2d::Zero();
      dp[c] = h;
      const double fd =
          (avoidance_v(kPr, (pi + dp - pj).norm()) - avoidance_v(kPr, (pi - dp - pj).norm())) /
          (2 * h);
      const double an = Om * p_ij[c];
      EXPECT_NEAR(an, fd, 1e-5 * (1.0 + std::abs(fd))) << "d " << d << " component " << c;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 400);
}

TEST(AvoidanceOmega, ZeroAtOrInsideSafetyRadius) {
  EXPECT_EQ(avoidance_Omega(kPr, 3.0), 0.0);
  EXPECT_EQ(avoidance_Omega(kPr, 2.0), 0.0);
}

TEST(PairRadii, ObstacleRadiusAddsToBoth) {
  const PairRadii a = pair_radii(kAp, 0.0);
  EXPECT_DOUBLE_EQ(a.r, 3.0);
  EXPECT_DOUBLE_EQ(a.R_d, 6.0);
  const PairRadii b = pair_radii(kAp, 1.25);
  EXPECT_DOUBLE_EQ(b.r, 4.25);
  EXPECT_DOUBLE_EQ(b.R_d, 7.25);
  // So an obstacle of radius 1 at centre distance 6.5 (surface 5.5) is inside R_d.
  EXPECT_GT(avoidance_v(pair_radii(kAp, 1.0), 6.5), 0.0);
  EXPECT_EQ(avoidance_v(pair_radii(kAp, 0.0), 6.5), 0.0);
}

TEST(AvoidanceW, PositiveExactlyInTheBandBetaToSqrtAlphaBeta) {
  const double a = kAp.alpha, b = kAp.beta;
  const double top = std::sqrt(a * b);
  int inside = 0, outside_cone_band = 0;
  const int n = 200001;
  for (int k = 0; k < n; ++k) {
    const double phi = -kPi + 2.0 * kPi * k / (n - 1);
    const double ap = std::abs(phi);
    if (std::abs(ap - b) < 1e-12 || std::abs(ap - top) < 1e-12) continue;
    const bool band = ap > b && ap < top;
    const double w = avoidance_w(a, b, phi);
    ASSERT_GE(w, 0.0) << phi;
    ASSERT_EQ(w > 0.0, band) << "phi " << phi << " w " << w;
    EXPECT_EQ(avoidance_W(a, b, phi) > 0.0, band) << phi;
    if (band) ++inside;
    if (ap > top && ap < a) ++outside_cone_band;  // in the cone, past sqrt(alpha beta): w = 0
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside_cone_band, 1000);
  // W stays in [0, 1) and tends to 1 at the pole |phi| -> beta+.
  EXPECT_GT(avoidance_W(a, b, b + 1e-9), 0.999999);
  EXPECT_LE(avoidance_W(a, b, b + 1e-9), 1.0);
}

TEST(AvoidanceW, KnownValue) {
  const double a = kAp.alpha, b = kAp.beta;
  const double phi = 0.3;
  const double f = 2.0 * (a * b - phi * phi) / (b * b - phi * phi);
  ASSERT_LT(f, 0.0);
  EXPECT_NEAR(avoidance_w(a, b, phi), f * f, 1e-12);
  EXPECT_NEAR(avoidance_w(a, b, -phi), f * f, 1e-12);  // even in phi
}

TEST(AvoidanceW, DerivativeMatchesFiniteDifferencesInsideTheBand) {
  const double a = kAp.alpha, b = kAp.beta;
  const double top = std::sqrt(a * b);
  std::mt19937 rng(8);
  for (int n = 0; n < 300; ++n) {
    double phi = uniform(rng, b + 0.01, top - 0.002);
    if (n % 2) phi = -phi;
    const double h = 1e-7;
    const double fd = (avoidance_w(a, b, phi + h) - avoidance_w(a, b, phi - h)) / (2 * h);
    const double an = avoidance_dw_dphi(a, b, phi);
    EXPECT_NEAR(an, fd, 1e-5 * (1.0 + std::abs(fd))) << phi;
    // w grows towards the pole at beta: dw/dphi has the sign of -phi.
    EXPECT_LT(an * phi, 0.0) << phi;
  }
  // Outside the band the derivative is zero, like w.
  for (double phi : {0.0, 0.1, -0.2, top + 0.01, 0.5, 1.0, 3.0, -2.0})
    EXPECT_EQ(avoidance_dw_dphi(a, b, phi), 0.0) << phi;
}

TEST(AvoidanceSigma, ZeroLinearOne) {
  const double a = kAp.alpha, b = kAp.beta;
  EXPECT_EQ(avoidance_sigma(a, b, 0.0), 0.0);
  EXPECT_EQ(avoidance_sigma(a, b, 0.99 * b), 0.0);
  EXPECT_EQ(avoidance_sigma(a, b, -0.99 * b), 0.0);
  EXPECT_NEAR(avoidance_sigma(a, b, b), 0.0, 1e-15);
  EXPECT_NEAR(avoidance_sigma(a, b, 0.5 * (a + b)), 0.5, 1e-12);
  EXPECT_NEAR(avoidance_sigma(a, b, -0.5 * (a + b)), 0.5, 1e-12);
  EXPECT_NEAR(avoidance_sigma(a, b, b + 0.25 * (a - b)), 0.25, 1e-12);
  EXPECT_NEAR(avoidance_sigma(a, b, a), 1.0, 1e-15);
  EXPECT_EQ(avoidance_sigma(a, b, 1.01 * a), 1.0);
  EXPECT_EQ(avoidance_sigma(a, b, -2.0), 1.0);
  EXPECT_EQ(avoidance_sigma(a, b, kPi), 1.0);
}

TEST(AvoidanceA, InUnitIntervalAndBlendsVAndP) {
  std::mt19937 rng(4);
  for (int n = 0; n < 5000; ++n) {
    const double d = uniform(rng, 2.5, 8.0);
    const double phi = uniform(rng, -kPi, kPi);
    const double A = avoidance_A(kAp, kPr, d, phi);
    ASSERT_GE(A, 0.0) << d << " " << phi;
    ASSERT_LE(A, 1.0) << d << " " << phi;
    if (d >= 6.0) {
      ASSERT_EQ(A, 0.0);
    }
  }
  const double V = avoidance_V(kPr, 4.5);
  // Dead ahead: A = V. Outside the cone: A = P = V W, and W = 0 past sqrt(alpha beta).
  EXPECT_NEAR(avoidance_A(kAp, kPr, 4.5, 0.1), V, 1e-12);
  EXPECT_EQ(avoidance_A(kAp, kPr, 4.5, 1.0), 0.0);
  // In the band: sigma P + (1 - sigma) V.
  const double phi = 0.3;
  const double s = avoidance_sigma(kAp.alpha, kAp.beta, phi);
  const double P = V * avoidance_W(kAp.alpha, kAp.beta, phi);
  EXPECT_NEAR(avoidance_A(kAp, kPr, 4.5, phi), s * P + (1 - s) * V, 1e-12);
}

TEST(Bearing, OfAPointInTheBodyFrame) {
  const Pose q{1.0, 2.0, kPi / 2.0};
  EXPECT_NEAR(bearing(q, {1.0, 5.0}), 0.0, 1e-12);            // straight ahead
  EXPECT_NEAR(bearing(q, {0.0, 2.0}), kPi / 2.0, 1e-12);      // to the left
  EXPECT_NEAR(bearing(q, {3.0, 2.0}), -kPi / 2.0, 1e-12);     // to the right
  EXPECT_NEAR(std::abs(bearing(q, {1.0, 0.0})), kPi, 1e-12);  // behind
  EXPECT_NEAR(bearing(q, {0.0, 3.0}), kPi / 4.0, 1e-12);
  // Wrapped: heading near pi, point just to the right of behind-left.
  const Pose r{0.0, 0.0, 3.0};
  const double phi = bearing(r, {std::cos(-3.0), std::sin(-3.0)});
  EXPECT_NEAR(phi, 2.0 * kPi - 6.0, 1e-12);
  EXPECT_GT(phi, -kPi);
  EXPECT_LE(phi, kPi);
}

TEST(BackingSpeedBound, PaperNumbers) {
  // 3 k_u alpha (C* R)^2 / cos(alpha) with k_u 0.3, alpha pi/6, C* 0.7, R 6.
  const double by_hand = 3.0 * 0.3 * (kPi / 6.0) * (4.2 * 4.2) / std::cos(kPi / 6.0);
  const double b = backing_speed_bound(0.3, kPi / 6.0, 0.7, 6.0);
  EXPECT_NEAR(b, by_hand, 1e-12);
  EXPECT_NEAR(b, 9.6, 0.01);
  // The spec's "k_i > 32 k_u".
  EXPECT_NEAR(b / 0.3, 32.0, 0.05);
  // The default k_i satisfies it.
  EXPECT_GT(kAp.k_i, b);
}

TEST(AvoidanceTightBound, MeanGradientConvergesAndMatchesTheSpec) {
  const SensingParams sp{6.0, kPi / 6.0};
  const double coarse = mean_heading_gradient(sp);           // the default 2000 x 400 grid
  const double fine = mean_heading_gradient(sp, 4000, 800);  // 4 times the cells
  EXPECT_NEAR(coarse, fine, 0.005 * fine);
  // Spec section 6: the integral of |dS/ds| over the footprint (area 18.85) is "about 1.9".
  // Converged it is 2.00 (a Cartesian midpoint grid gives 1.85 at h = 0.1, 1.98 at 0.05 and
  // 2.00 at 0.01; this polar grid 1.990), so the spec's figures are some 5 % low.
  const double area = sp.alpha * sp.R * sp.R;
  EXPECT_NEAR(area, 18.85, 0.01);
  EXPECT_NEAR(coarse * area, 2.0, 0.02);
  EXPECT_NEAR(coarse * area, 1.9, 0.12);
  // ... so the tight bound is about 3.4 k_u (the spec: "about 3.2 k_u"), against 32 k_u.
  const double tight = tight_backing_speed_bound(sp, 0.3, 0.7);
  EXPECT_NEAR(tight / 0.3, 3.38, 0.02);
  EXPECT_NEAR(tight / 0.3, 3.2, 0.07 * 3.2);
  EXPECT_NEAR(tight, backing_speed_bound(0.3, sp.alpha, 0.7, sp.R) * coarse, 1e-12);
  // It scales with k_u and C*^2 as (27a) does.
  EXPECT_NEAR(tight_backing_speed_bound(sp, 0.6, 0.7), 2.0 * tight, 1e-12);
  EXPECT_NEAR(tight_backing_speed_bound(sp, 0.3, 1.4), 4.0 * tight, 1e-9);
}

}  // namespace
}  // namespace covsim
