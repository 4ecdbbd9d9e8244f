// The sector's outline (drawn by the heatmaps and the overview) and the rear fan's bearings
// (cast by the rear proximity sensor) against the sector that S and the coverage pass use.
#include "covsim/core/sector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace covsim {
namespace {

const SensingParams kPaper{6.0, kPi / 6};

TEST(SectorOutline, ApexThenTheArcFromRightEdgeToLeftEdge) {
  const Pose q{3.0, -2.0, 2.5};
  const int n = 32;
  const std::vector<Eigen::Vector2d> o = sector_outline(kPaper, q, n);
  ASSERT_EQ(o.size(), static_cast<std::size_t>(n + 2));
  EXPECT_EQ(o[0], q.position());
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector2d d = o[static_cast<std::size_t>(k + 1)] - q.position();
    EXPECT_NEAR(d.norm(), kPaper.R, 1e-12) << k;
    const double bearing = wrap_angle(std::atan2(d.y(), d.x()) - q.theta);
    EXPECT_NEAR(bearing, -kPaper.alpha + 2.0 * kPaper.alpha * k / n, 1e-12) << k;
  }
}

TEST(SectorOutline, BoundsTheSectorThatSUses) {
  // Just inside the arc (towards the apex) is inside the sector; just outside is not. The
  // arc's end points lie on the straight edges, which are not strictly inside.
  const Pose q{-1.0, 4.0, -0.7};
  const std::vector<Eigen::Vector2d> o = sector_outline(kPaper, q, 16);
  for (std::size_t k = 2; k + 1 < o.size(); ++k) {
    const Eigen::Vector2d d = o[k] - q.position();
    EXPECT_TRUE(in_sector(kPaper, q, q.position() + 0.999 * d)) << k;
    EXPECT_FALSE(in_sector(kPaper, q, q.position() + 1.001 * d)) << k;
  }
}

TEST(SectorOutline, NeedsOneArcSegment) {
  EXPECT_EQ(sector_outline(kPaper, Pose{}, 1).size(), 3u);
  EXPECT_THROW(sector_outline(kPaper, Pose{}, 0), std::invalid_argument);
}

TEST(RearFan, SpansTheRearFootprintEvenly) {
  for (int n : {2, 3, 16}) {
    const std::vector<double> b = rear_fan_bearings(kPaper.alpha, n);
    ASSERT_EQ(b.size(), static_cast<std::size_t>(n));
    EXPECT_DOUBLE_EQ(b.front(), kPi - kPaper.alpha) << n;
    EXPECT_NEAR(b.back(), kPi + kPaper.alpha, 1e-15) << n;
    for (std::size_t k = 0; k < b.size(); ++k) {
      EXPECT_NEAR(b[k] + b[b.size() - 1 - k], 2.0 * kPi, 1e-14)
          << n << " ray " << k;  // symmetric about pi
      if (k > 0) {
        EXPECT_NEAR(b[k] - b[k - 1], 2.0 * kPaper.alpha / (n - 1), 1e-14) << n << " ray " << k;
      }
    }
  }
}

TEST(RearFan, RaysLieInTheSectorMirroredBehindTheRobot) {
  const Pose q{2.0, 1.0, 0.4};
  const Pose behind{q.x, q.y, q.theta + kPi};
  const std::vector<double> b = rear_fan_bearings(kPaper.alpha, 16);
  for (std::size_t k = 1; k + 1 < b.size(); ++k) {  // the end rays lie on the edges
    const double a = q.theta + b[k];
    const Eigen::Vector2d p =
        q.position() + 0.5 * kPaper.R * Eigen::Vector2d(std::cos(a), std::sin(a));
    EXPECT_TRUE(in_sector(kPaper, behind, p)) << k;
    EXPECT_FALSE(in_sector(kPaper, q, p)) << k;
  }
}

TEST(RearFan, NeedsTwoRays) {
  EXPECT_THROW(rear_fan_bearings(kPaper.alpha, 1), std::invalid_argument);
  EXPECT_THROW(rear_fan_bearings(kPaper.alpha, 0), std::invalid_argument);
}

}  // namespace
}  // namespace covsim
