// The exact unicycle step against fine forward Euler, known arcs and lines, and omega -> 0.
#include "covsim/core/unicycle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace covsim {
namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

// Forward Euler with n substeps: the reference integrate_unicycle must agree with.
Pose euler(const Pose& q, const Command& c, double dt, int n) {
  double x = q.x, y = q.y, th = q.theta;
  const double h = dt / n;
  for (int k = 0; k < n; ++k) {
    x += c.u * std::cos(th) * h;
    y += c.u * std::sin(th) * h;
    th += c.omega * h;
  }
  return {x, y, th};
}

TEST(IntegrateUnicycle, MatchesFineEulerOnRandomCommands) {
  std::mt19937 rng(2024);
  for (int n = 0; n < 12; ++n) {
    const Pose q{uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, -kPi, kPi)};
    // Every fourth case drives straight: the omega = 0 branch.
    const Command c{uniform(rng, -3, 3), n % 4 == 0 ? 0.0 : uniform(rng, -4, 4)};
    const double dt = uniform(rng, 0.01, 1.5);
    const Pose exact = integrate_unicycle(q, c, dt);
    const Pose ref = euler(q, c, dt, 100000);
    const double tol = 1e-4 * (1.0 + std::abs(c.u) * dt * (1.0 + std::abs(c.omega) * dt));
    EXPECT_NEAR(exact.x, ref.x, tol) << "case " << n;
    EXPECT_NEAR(exact.y, ref.y, tol) << "case " << n;
    EXPECT_NEAR(wrap_angle(exact.theta - ref.theta), 0.0, 1e-9) << "case " << n;
    EXPECT_GT(exact.theta, -kPi);
    EXPECT_LE(exact.theta, kPi);
  }
}

TEST(IntegrateUnicycle, KnownArcsAndLines) {
  // Quarter circle of radius 2 to the left, starting at the origin heading +x.
  const Pose a = integrate_unicycle({0, 0, 0}, {2.0, 1.0}, kPi / 2.0);
  EXPECT_NEAR(a.x, 2.0, 1e-12);
  EXPECT_NEAR(a.y, 2.0, 1e-12);
  EXPECT_NEAR(a.theta, kPi / 2.0, 1e-12);
  // Straight up at 2 m/s for 1.5 s.
  const Pose b = integrate_unicycle({1, 1, kPi / 2.0}, {2.0, 0.0}, 1.5);
  EXPECT_NEAR(b.x, 1.0, 1e-12);
  EXPECT_NEAR(b.y, 4.0, 1e-12);
  EXPECT_NEAR(b.theta, kPi / 2.0, 1e-15);
  // Backwards straight.
  const Pose c = integrate_unicycle({0, 0, 0}, {-1.0, 0.0}, 2.0);
  EXPECT_NEAR(c.x, -2.0, 1e-12);
  EXPECT_NEAR(c.y, 0.0, 1e-12);
  // Turning in place does not move.
  const Pose d = integrate_unicycle({3, 4, 0.3}, {0.0, 2.0}, 0.5);
  EXPECT_DOUBLE_EQ(d.x, 3.0);
  EXPECT_DOUBLE_EQ(d.y, 4.0);
  EXPECT_NEAR(d.theta, 1.3, 1e-12);
  // Heading wraps.
  const Pose e = integrate_unicycle({0, 0, 3.0}, {0.0, 1.0}, 1.0);
  EXPECT_NEAR(e.theta, 4.0 - 2.0 * kPi, 1e-12);
}

TEST(IntegrateUnicycle, TinyOmegaIsContinuousWithStraightLine) {
  const Pose q{0.5, -0.5, 0.7};
  const Pose straight = integrate_unicycle(q, {1.5, 0.0}, 0.2);
  for (double w : {1e-12, 1e-9, 1e-8, 1e-7, 1e-6}) {
    const Pose p = integrate_unicycle(q, {1.5, w}, 0.2);
    EXPECT_NEAR(p.x, straight.x, 1e-6) << w;
    EXPECT_NEAR(p.y, straight.y, 1e-6) << w;
  }
}

}  // namespace
}  // namespace covsim
