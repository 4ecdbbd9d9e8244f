#include "covsim/core/sensing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace covsim {
namespace {

const SensingParams kPaper{6.0, kPi / 6.0};

Eigen::Vector2d polar(const Pose& q, double rho, double phi) {
  return {q.x + rho * std::cos(q.theta + phi), q.y + rho * std::sin(q.theta + phi)};
}

// A point strictly inside the sector, at least `margin` (relative) away from every edge.
struct Interior {
  double rho, phi;
};
Interior random_interior(std::mt19937_64& rng, const SensingParams& sp, double margin) {
  std::uniform_real_distribution<double> ur(margin * sp.R, (1.0 - margin) * sp.R);
  std::uniform_real_distribution<double> ua(-(1.0 - margin) * sp.alpha, (1.0 - margin) * sp.alpha);
  return {ur(rng), ua(rng)};
}

TEST(Sensing, ZeroOutsideOnBoundaryAndAtApex) {
  const Pose q{1.0, 2.0, 0.7};
  EXPECT_EQ(sensing(kPaper, q, q.position()), 0.0);             // apex
  EXPECT_EQ(sensing(kPaper, q, polar(q, kPaper.R, 0.0)), 0.0);  // on the arc
  // On an edge: zero up to the rounding of the point's coordinates.
  EXPECT_LT(sensing(kPaper, q, polar(q, 3.0, kPaper.alpha)), 1e-12);
  EXPECT_LT(sensing(kPaper, q, polar(q, 3.0, -kPaper.alpha)), 1e-12);
  EXPECT_EQ(
      sensing(kPaper, Pose{},
              Eigen::Vector2d(3.0 * std::cos(kPaper.alpha), 3.0 * std::sin(kPaper.alpha) + 1e-9)),
      0.0);
  EXPECT_EQ(sensing(kPaper, q, polar(q, 6.5, 0.0)), 0.0);  // beyond R
  EXPECT_EQ(sensing(kPaper, q, polar(q, 3.0, 0.6)), 0.0);  // beside the cone
  EXPECT_EQ(sensing(kPaper, q, polar(q, 3.0, kPi)), 0.0);  // behind
  // Just behind the robot, where an unwrapped bearing would read |phi| < alpha.
  // Heading pi - 0.1 and a point at world angle -pi + 0.05: the raw difference is
  // -2 pi + 0.15, so only a wrapped bearing sees it 0.15 rad off the axis, inside the cone.
  const Pose back{0.0, 0.0, kPi - 0.1};
  const Eigen::Vector2d across_cut(2.0 * std::cos(-kPi + 0.05), 2.0 * std::sin(-kPi + 0.05));
  EXPECT_NEAR(sensing(kPaper, back, across_cut), sensing(kPaper, Pose{}, polar(Pose{}, 2.0, 0.15)),
              1e-12);
  EXPECT_GT(sensing(kPaper, back, across_cut), 0.0);
}

TEST(Sensing, PositiveInsideAndBelowSupremum) {
  std::mt19937_64 rng(7);
  const double sup = sensing_supremum(kPaper);
  EXPECT_NEAR(sup, 1.0 / (1.0 / 36.0 + 12.0 / kPi), 1e-15);
  EXPECT_NEAR(sup, 0.2600, 5e-4);
  for (int k = 0; k < 2000; ++k) {
    const Pose q{0.0, 0.0, std::uniform_real_distribution<double>(-kPi, kPi)(rng)};
    const Interior p = random_interior(rng, kPaper, 1e-3);
    const double s = sensing(kPaper, q, polar(q, p.rho, p.phi));
    EXPECT_GT(s, 0.0);
    EXPECT_LT(s, sup);
  }
  // The supremum is approached at the apex on the axis.
  EXPECT_NEAR(sensing(kPaper, Pose{}, Eigen::Vector2d(1e-4, 0.0)), sup, 1e-6);
}

TEST(Sensing, SymmetricInBearing) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 500; ++k) {
    const Pose q{0.3, -0.2, 1.1};
    const Interior p = random_interior(rng, kPaper, 1e-3);
    EXPECT_NEAR(sensing(kPaper, q, polar(q, p.rho, p.phi)),
                sensing(kPaper, q, polar(q, p.rho, -p.phi)), 1e-14);
  }
}

TEST(Sensing, GradientMatchesCentralDifferences) {
  std::mt19937_64 rng(11);
  const double eps = 1e-6;
  for (int k = 0; k < 2000; ++k) {
    const Pose q{std::uniform_real_distribution<double>(-5, 5)(rng),
                 std::uniform_real_distribution<double>(-5, 5)(rng),
                 std::uniform_real_distribution<double>(-kPi, kPi)(rng)};
    // Stay away from the arc, where |dS/dq| grows as 1/C1 changes over a hair-thin shell.
    const Interior ip = random_interior(rng, kPaper, 0.02);
    const Eigen::Vector2d p = polar(q, ip.rho, ip.phi);
    const SensingValue v = sensing_with_gradient(kPaper, q, p);
    EXPECT_NEAR(v.S, sensing(kPaper, q, p), 1e-15);
    for (int c = 0; c < 3; ++c) {
      Pose a = q, b = q;
      (c == 0 ? a.x : c == 1 ? a.y : a.theta) += eps;
      (c == 0 ? b.x : c == 1 ? b.y : b.theta) -= eps;
      const double fd = (sensing(kPaper, a, p) - sensing(kPaper, b, p)) / (2 * eps);
      EXPECT_NEAR(v.dS_dq[c], fd, 1e-6 * (1.0 + std::abs(fd)))
          << "component " << c << " at rho " << ip.rho << " phi " << ip.phi;
    }
  }
}

TEST(Sensing, AxisGradientPointsTowardsThePoint) {
  // The erratum of spec section 1: on the axis dS/dp = +2 (p~ - p) / (2 C1/alpha + 1)^2.
  const Pose q{0, 0, 0};
  for (double rho : {0.5, 2.0, 4.0, 5.9}) {
    const SensingValue v = sensing_with_gradient(kPaper, q, Eigen::Vector2d(rho, 0.0));
    const double c1 = kPaper.R * kPaper.R - rho * rho;
    EXPECT_NEAR(v.dS_dq[0], 2.0 * rho / std::pow(2.0 * c1 / kPaper.alpha + 1.0, 2), 1e-12);
    EXPECT_NEAR(v.dS_dq[1], 0.0, 1e-12);
    EXPECT_NEAR(v.dS_dq[2], 0.0, 1e-12);
  }
}

TEST(Sensing, RowSpanCoversExactlyTheSector) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < 200; ++k) {
    const Pose q{0.0, 0.0, std::uniform_real_distribution<double>(-kPi, kPi)(rng)};
    const Bounds b = sector_bounds(kPaper, q);
    const double y = std::uniform_real_distribution<double>(-6.5, 6.5)(rng);
    double x0 = 0, x1 = 0;
    const bool any = sector_row_span(kPaper, q, y, x0, x1);
    for (double x = -6.5; x <= 6.5; x += 0.01) {
      const Eigen::Vector2d p(x, y);
      if (!in_sector(kPaper, q, p)) continue;
      ASSERT_TRUE(any) << "row " << y << " has sector points but no span";
      EXPECT_GE(x, x0 - 1e-9);
      EXPECT_LE(x, x1 + 1e-9);
      EXPECT_GE(x, b.xmin - 1e-9);
      EXPECT_LE(x, b.xmax + 1e-9);
      EXPECT_GE(y, b.ymin - 1e-9);
      EXPECT_LE(y, b.ymax + 1e-9);
    }
    if (any) {
      // The span is tight: its ends lie on the sector's closure.
      for (double x : {x0, x1}) {
        const Eigen::Vector2d d(x - q.x, y - q.y);
        const double phi = std::abs(wrap_angle(std::atan2(d.y(), d.x()) - q.theta));
        const bool on_arc = std::abs(d.norm() - kPaper.R) < 1e-9;
        const bool on_edge = std::abs(phi - kPaper.alpha) < 1e-9 || d.norm() < 1e-9;
        EXPECT_TRUE(on_arc || on_edge) << "span end " << x << " at row " << y;
      }
    }
  }
}

}  // namespace
}  // namespace covsim
