// The cells some footprint can reach from positions that keep a stand-off from obstacles.
#include "covsim/core/reachable.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace covsim {
namespace {

// One obstacle alone in a large D: the free set is everything outside the circle of radius
// radius + standoff, so a cell is out of reach exactly when it lies within
// radius + standoff - reach of the centre.
TEST(ReachableCells, LeaveTheRingAnObstaclesStandOffHides) {
  const Grid g = make_grid(Domain{0, 0, 20, 20}, 0.05);
  const std::vector<Obstacle> obstacles{{{10.0, 10.0}, 1.0, 1.0}};
  const std::vector<std::uint8_t> mask = domain_mask(g, obstacles);
  const double standoff = 3.0, reach = 2.449489742783178;
  const std::vector<std::uint8_t> in = reachable_cells(g, mask, obstacles, standoff, reach);
  const double edge = 1.0 + standoff - reach;  // 1.55 m from the centre
  std::int64_t hidden = 0;
  for (int iy = 0; iy < g.ny; ++iy) {
    for (int ix = 0; ix < g.nx; ++ix) {
      const std::size_t k = g.index(ix, iy);
      const double d = std::hypot(g.centre_x(ix) - 10.0, g.centre_y(iy) - 10.0);
      if (!mask[k]) {
        EXPECT_EQ(in[k], 0) << ix << " " << iy;
        continue;
      }
      hidden += in[k] ? 0 : 1;
      // The sampled boundary is exact to h / 8: cells that close to the edge may go either way.
      if (std::abs(d - edge) < g.h / 8) continue;
      EXPECT_EQ(in[k], d < edge ? 0 : 1) << "cell at " << d << " m from the centre";
    }
  }
  // The ring of radii 1 and 1.55 m: pi (1.55^2 - 1) = 4.41 m^2, 1,764 cells of 0.05 m (the
  // lattice's count of cell centres differs from the area by about its perimeter's cells / 10).
  EXPECT_NEAR(static_cast<double>(hidden), kPi * (edge * edge - 1.0) / (g.h * g.h), 30.0);
}

TEST(ReachableCells, AFootprintThatReachesPastTheStandOffSeesEveryCell) {
  const Grid g = make_grid(Domain{0, 0, 25, 25}, 0.05);
  const std::vector<Obstacle> obstacles{{{11.0, 15.0}, 1.0, 1.0}, {{15.0, 5.0}, 1.0, 1.0}};
  const std::vector<std::uint8_t> mask = domain_mask(g, obstacles);
  const std::vector<std::uint8_t> in = reachable_cells(g, mask, obstacles, 3.0, 6.0);
  EXPECT_EQ(in, mask);
}

TEST(ReachableCells, AnObstacleAtDsEdgeIsSeenOnlyFromWhereRobotsMayBe) {
  // The obstacle's stand-off reaches past D's left side: robot positions are in D, so the
  // cells between the obstacle and the side are reached only from above, below and the right.
  const Grid g = make_grid(Domain{0, 0, 10, 10}, 0.05);
  const std::vector<Obstacle> obstacles{{{1.5, 5.0}, 1.0, 1.0}};
  const std::vector<std::uint8_t> mask = domain_mask(g, obstacles);
  const std::vector<std::uint8_t> in = reachable_cells(g, mask, obstacles, 3.0, 2.0);
  // (0.2, 5): 1.3 m left of the centre; its nearest free point in D is at (0, 5 +- 3.72),
  // 3.72 m away.
  EXPECT_EQ(in[g.index(4, 100)], 0);
  // (1.5, 7.4): 2.4 m above the centre, 1.6 m below the free circle.
  EXPECT_EQ(in[g.index(30, 148)], 1);
}

TEST(ReachableCells, MatchABruteForceSearchWhereStandOffsOverlapAndMeetDsEdge) {
  // Two obstacles whose stand-offs overlap, and one whose stand-off crosses D's side: the
  // distance from each cell to the nearest free position, by a search over positions 2 cm apart.
  const Grid g = make_grid(Domain{0, 0, 12, 10}, 0.2);
  const std::vector<Obstacle> obstacles{
      {{4.0, 5.0}, 1.0, 1.0}, {{7.5, 5.5}, 0.8, 1.0}, {{10.8, 2.0}, 0.5, 1.0}};
  const double standoff = 2.0, reach = 1.5, step = 0.02;
  const std::vector<std::uint8_t> mask = domain_mask(g, obstacles);
  const std::vector<std::uint8_t> in = reachable_cells(g, mask, obstacles, standoff, reach);
  auto free = [&](double x, double y) {
    for (const Obstacle& o : obstacles)
      if (std::hypot(x - o.centre.x(), y - o.centre.y()) < o.radius + standoff) return false;
    return true;
  };
  int checked = 0, hidden = 0;
  for (int iy = 0; iy < g.ny; ++iy) {
    for (int ix = 0; ix < g.nx; ++ix) {
      const std::size_t k = g.index(ix, iy);
      if (!mask[k]) continue;
      const double cx = g.centre_x(ix), cy = g.centre_y(iy);
      if (free(cx, cy)) {
        EXPECT_EQ(in[k], 1);
        continue;
      }
      double best = std::numeric_limits<double>::infinity();
      for (double x = std::max(0.0, cx - reach - step); x <= std::min(12.0, cx + reach + step);
           x += step)
        for (double y = std::max(0.0, cy - reach - step); y <= std::min(10.0, cy + reach + step);
             y += step)
          if (free(x, y)) best = std::min(best, std::hypot(x - cx, y - cy));
      if (std::abs(best - reach) < 2.0 * step) continue;  // the search's own error
      EXPECT_EQ(in[k], best < reach ? 1 : 0) << "cell (" << cx << ", " << cy << ") " << best;
      ++checked;
      hidden += in[k] ? 0 : 1;
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_GT(hidden, 30);
}

}  // namespace
}  // namespace covsim
