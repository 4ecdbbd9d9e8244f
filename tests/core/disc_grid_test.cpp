// DiscGrid against brute force over every disc: near() exactly the discs whose surface lies
// within reach, along() a superset of the discs meeting the widened segment, nearest_surface()
// the brute-force minimum bit for bit; on both sides of the origin, with mixed radii, points
// outside the grid's box, reach 0, and a far outlier that must not blow the grid up.
#include "covsim/core/disc_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace covsim {
namespace {

using Indices = std::vector<std::size_t>;
using Points = std::vector<Eigen::Vector2d>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Radius of disc j as build() sees it: radii[j], or `radius` for all when radii is empty.
double radius_of(const std::vector<double>& radii, double radius, std::size_t j) {
  return radii.empty() ? radius : radii[j];
}

// The same expression as the contract: |c - p| - r.
double surface(const Eigen::Vector2d& c, double r, const Eigen::Vector2d& p) {
  return (c - p).norm() - r;
}

Indices brute_near(const Points& c, const std::vector<double>& radii, double radius,
                   const Eigen::Vector2d& p, double reach) {
  Indices out;
  for (std::size_t j = 0; j < c.size(); ++j)
    if (surface(c[j], radius_of(radii, radius, j), p) <= reach) out.push_back(j);
  return out;
}

double brute_nearest(const Points& c, const std::vector<double>& radii, double radius,
                     const Eigen::Vector2d& p) {
  double best = kInf;
  for (std::size_t j = 0; j < c.size(); ++j)
    best = std::min(best, surface(c[j], radius_of(radii, radius, j), p));
  return best;
}

// Exact distance from c to the segment a-b (a point when a == b).
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).norm();
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

Indices near(const DiscGrid& g, const Eigen::Vector2d& p, double reach) {
  Indices out{12345};  // stale content must be replaced
  g.near(p, reach, out);
  return out;
}

Indices along(const DiscGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double reach) {
  Indices out{12345};
  g.along(a, b, reach, out);
  return out;
}

// Checks one query point (and a segment from it to q) against brute force.
void check_point(const DiscGrid& grid, const Points& c, const std::vector<double>& radii,
                 double radius, const Eigen::Vector2d& p, const Eigen::Vector2d& q, double reach) {
  SCOPED_TRACE(testing::Message() << "p = (" << p.x() << ", " << p.y() << "), q = (" << q.x()
                                  << ", " << q.y() << "), reach = " << reach);
  EXPECT_EQ(near(grid, p, reach), brute_near(c, radii, radius, p, reach));
  const double want = brute_nearest(c, radii, radius, p);
  const double got = grid.nearest_surface(p);
  EXPECT_EQ(bits(got), bits(want)) << "got " << got << ", want " << want;

  const Indices cand = along(grid, p, q, reach);
  EXPECT_TRUE(std::is_sorted(cand.begin(), cand.end()));
  EXPECT_EQ(std::adjacent_find(cand.begin(), cand.end()), cand.end()) << "duplicates";
  for (std::size_t j : cand) EXPECT_LT(j, c.size());
  for (std::size_t j = 0; j < c.size(); ++j) {
    if (segment_distance(p, q, c[j]) - radius_of(radii, radius, j) <= reach) {
      EXPECT_TRUE(std::binary_search(cand.begin(), cand.end(), j))
          << "disc " << j << " meets the segment but along() misses it";
    }
  }
}

TEST(DiscGrid, RejectsABadCell) {
  EXPECT_THROW(DiscGrid{0.0}, std::invalid_argument);
  EXPECT_THROW(DiscGrid{-1.0}, std::invalid_argument);
  EXPECT_THROW(DiscGrid{kInf}, std::invalid_argument);
  EXPECT_THROW(DiscGrid{std::nan("")}, std::invalid_argument);
}

TEST(DiscGrid, EmptyGridFindsNothing) {
  DiscGrid grid(1.0);
  EXPECT_EQ(grid.size(), 0u);
  EXPECT_EQ(near(grid, {0.0, 0.0}, 10.0), Indices{});
  EXPECT_EQ(grid.nearest_surface({0.0, 0.0}), kInf);
  grid.build({}, {});
  EXPECT_EQ(near(grid, {3.0, -2.0}, 1e9), Indices{});
  EXPECT_EQ(along(grid, {-1e3, -1e3}, {1e3, 1e3}, 5.0), Indices{});
  EXPECT_EQ(grid.nearest_surface({3.0, -2.0}), kInf);
  // A rebuild to no discs forgets the old ones.
  grid.build({{0.0, 0.0}, {1.0, 1.0}}, {0.5, 0.5});
  EXPECT_EQ(near(grid, {0.0, 0.0}, 0.0), (Indices{0}));
  grid.build({}, {}, 0.5);
  EXPECT_EQ(grid.size(), 0u);
  EXPECT_EQ(near(grid, {0.0, 0.0}, 10.0), Indices{});
  EXPECT_EQ(along(grid, {0.0, 0.0}, {1.0, 1.0}, 10.0), Indices{});
  EXPECT_EQ(grid.nearest_surface({0.0, 0.0}), kInf);
}

TEST(DiscGrid, OneDisc) {
  const Points c{{-3.0, 4.0}};
  DiscGrid grid(0.5);
  grid.build(c, {}, 2.0);
  EXPECT_EQ(grid.size(), 1u);
  // On the surface: distance 0, inside reach 0.
  EXPECT_EQ(near(grid, {-1.0, 4.0}, 0.0), (Indices{0}));
  EXPECT_EQ(grid.nearest_surface({-1.0, 4.0}), 0.0);
  // Inside the disc: a negative distance, found with reach 0 and with a negative reach.
  EXPECT_EQ(grid.nearest_surface({-3.0, 4.0}), -2.0);
  EXPECT_EQ(near(grid, {-3.0, 4.0}, 0.0), (Indices{0}));
  EXPECT_EQ(near(grid, {-3.0, 4.0}, -2.0), (Indices{0}));
  EXPECT_EQ(near(grid, {-3.0, 4.0}, -2.5), Indices{});
  // 3-4-5 from the origin: surface 3 m away; reach is inclusive.
  EXPECT_EQ(grid.nearest_surface({0.0, 0.0}), 3.0);
  EXPECT_EQ(near(grid, {0.0, 0.0}, 3.0), (Indices{0}));
  EXPECT_EQ(near(grid, {0.0, 0.0}, std::nextafter(3.0, 0.0)), Indices{});
  // Far away on every side of the one-cell grid.
  for (const Eigen::Vector2d& p :
       Points{{-1e4, 4.0}, {1e4, 4.0}, {-3.0, -1e4}, {-3.0, 1e4}, {5e3, -7e3}, {-9e3, 2e3}}) {
    EXPECT_EQ(bits(grid.nearest_surface(p)), bits(surface(c[0], 2.0, p)));
    EXPECT_EQ(near(grid, p, surface(c[0], 2.0, p)), (Indices{0}));
    EXPECT_EQ(near(grid, p, 100.0), Indices{});
  }
  // A segment passing by at 1 m from the surface, its ends far outside the disc's box.
  EXPECT_EQ(along(grid, {-100.0, 7.0}, {100.0, 7.0}, 1.0), (Indices{0}));
  EXPECT_EQ(along(grid, {-100.0, 1e3}, {100.0, 1e3}, 1.0), Indices{});
}

TEST(DiscGrid, CommonRadiusOrOneEach) {
  const Points c{{0.0, 0.0}, {2.0, 0.0}, {4.0, 0.0}};
  DiscGrid grid(1.0);
  grid.build(c, {}, 0.5);
  EXPECT_EQ(near(grid, {1.0, 0.0}, 0.5), (Indices{0, 1}));
  grid.build(c, {0.1, 0.2, 1.6});
  EXPECT_EQ(near(grid, {1.0, 0.0}, 0.5), Indices{});
  EXPECT_EQ(near(grid, {1.0, 0.0}, 1.4), (Indices{0, 1, 2}));
  EXPECT_EQ(grid.nearest_surface({1.0, 0.0}), 1.0 - 0.2);
}

TEST(DiscGrid, CentresOnCellBorders) {
  // Integer centres with a 1 m pitch: every centre lies on a cell border, the worst case for
  // filing and for the query box's first and last cells.
  Points c;
  std::vector<double> r;
  for (int y = -4; y <= 4; ++y)
    for (int x = -6; x <= 3; ++x) {
      c.emplace_back(x, y);
      r.push_back(0.25 * ((x + y + 20) % 3));  // 0, 0.25, 0.5
    }
  DiscGrid grid(1.0);
  grid.build(c, r);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> ix(-9, 6), iy(-7, 7);
  std::uniform_int_distribution<int> quarter(0, 3);
  for (int t = 0; t < 3000; ++t) {
    // Points on the lattice and on its quarter points, reaches in quarters: exact ties.
    const Eigen::Vector2d p(ix(rng) + 0.25 * quarter(rng), iy(rng) + 0.25 * quarter(rng));
    const Eigen::Vector2d q(ix(rng) + 0.25 * quarter(rng), iy(rng) + 0.25 * quarter(rng));
    check_point(grid, c, r, 0.0, p, q, 0.25 * quarter(rng));
  }
}

struct Scene {
  std::uint64_t seed;
  std::size_t discs;
  double lo, hi;  ///< centres uniform in [lo, hi]^2 (m)
  bool mixed;     ///< radii uniform in [0.1, 5] m, else one radius 0.3 m for all
  double cell;    ///< grid pitch (m)
};

TEST(DiscGrid, MatchesBruteForceOnRandomDiscs) {
  const Scene scenes[] = {
      {1, 1, -5.0, 5.0, true, 0.5},     {2, 7, -30.0, -10.0, true, 1.0},
      {3, 200, -40.0, 25.0, true, 2.0}, {4, 1000, -60.0, 60.0, false, 1.0},
      {5, 500, -8.0, 8.0, true, 0.25},  {6, 300, 100.0, 130.0, false, 4.0},
      {7, 64, -1.0, 1.0, true, 10.0},   {8, 2000, -200.0, 0.0, true, 0.5},
  };
  for (const Scene& s : scenes) {
    SCOPED_TRACE(testing::Message() << "seed " << s.seed);
    std::mt19937_64 rng(s.seed);
    std::uniform_real_distribution<double> coord(s.lo, s.hi);
    std::uniform_real_distribution<double> rad(0.1, 5.0);
    Points c(s.discs);
    std::vector<double> r;
    for (auto& p : c) p = {coord(rng), coord(rng)};
    if (s.mixed)
      for (std::size_t j = 0; j < s.discs; ++j) r.push_back(rad(rng));
    const double radius = s.mixed ? 0.0 : 0.3;
    DiscGrid grid(s.cell);
    grid.build(c, r, radius);
    ASSERT_EQ(grid.size(), s.discs);
    // Queries over the discs' box widened by 40 m on each side: many lie outside the grid.
    const double span = s.hi - s.lo;
    std::uniform_real_distribution<double> qc(s.lo - 40.0 - 0.5 * span, s.hi + 40.0 + 0.5 * span);
    std::uniform_real_distribution<double> reach(0.0, 8.0);
    std::uniform_real_distribution<double> step(-6.0, 6.0);
    for (int t = 0; t < 600; ++t) {
      const Eigen::Vector2d p(qc(rng), qc(rng));
      const Eigen::Vector2d q = t % 5 == 0 ? p : p + Eigen::Vector2d(step(rng), step(rng));
      const double rch = t % 4 == 0 ? 0.0 : t % 4 == 1 ? 0.01 : reach(rng);
      check_point(grid, c, r, radius, p, q, rch);
    }
    // Long segments across the whole box, and from far outside it.
    for (int t = 0; t < 50; ++t) {
      const Eigen::Vector2d p(qc(rng), qc(rng)), q(qc(rng), qc(rng));
      check_point(grid, c, r, radius, p, q, t % 2 ? 0.0 : reach(rng));
    }
  }
}

TEST(DiscGrid, ReachEqualToADiscsDistanceFindsIt) {
  // near() is exact at the boundary: with reach the disc's own |c - p| - r (the contract's
  // expression) it is found, and with the next double below it is not.
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> coord(-20.0, 20.0), rad(0.1, 5.0);
  Points c(400);
  std::vector<double> r(c.size());
  for (std::size_t j = 0; j < c.size(); ++j) {
    c[j] = {coord(rng), coord(rng)};
    r[j] = rad(rng);
  }
  DiscGrid grid(0.7);
  grid.build(c, r);
  std::uniform_int_distribution<std::size_t> pick(0, c.size() - 1);
  std::uniform_real_distribution<double> qc(-35.0, 35.0);
  for (int t = 0; t < 4000; ++t) {
    const Eigen::Vector2d p(qc(rng), qc(rng));
    const std::size_t j = pick(rng);
    const double d = surface(c[j], r[j], p);
    const Indices at = near(grid, p, d);
    EXPECT_TRUE(std::binary_search(at.begin(), at.end(), j)) << "t " << t << " disc " << j;
    EXPECT_EQ(at, brute_near(c, r, 0.0, p, d));
    const double below = std::nextafter(d, -kInf);
    const Indices under = near(grid, p, below);
    EXPECT_FALSE(std::binary_search(under.begin(), under.end(), j));
    EXPECT_EQ(under, brute_near(c, r, 0.0, p, below));
  }
}

TEST(DiscGrid, FarOutlierKeepsTheGridSmallAndAnswersExact) {
  // 300 discs in a 20 m square and one at 1e6 m: at a 0.05 m pitch the box would hold
  // 4e14 cells. build() must widen the pitch (a regression runs out of memory here).
  for (const Eigen::Vector2d& far : Points{{1e6, 1e6}, {1e6, 0.0}, {-1e6, 3.0}, {0.0, -1e6}}) {
    SCOPED_TRACE(testing::Message() << "outlier (" << far.x() << ", " << far.y() << ")");
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> coord(-10.0, 10.0), rad(0.1, 5.0);
    Points c(300);
    std::vector<double> r(c.size() + 1);
    for (std::size_t j = 0; j < c.size(); ++j) {
      c[j] = {coord(rng), coord(rng)};
      r[j] = rad(rng);
    }
    c.insert(c.begin() + 150, far);  // not last: order must still hold
    r[300] = rad(rng);
    DiscGrid grid(0.05);
    grid.build(c, r);
    ASSERT_EQ(grid.size(), c.size());
    std::uniform_real_distribution<double> qc(-30.0, 30.0), reach(0.0, 8.0), off(-50.0, 50.0);
    for (int t = 0; t < 400; ++t) {
      // Near the cluster, near the outlier, and half way.
      const Eigen::Vector2d p =
          t % 3 == 0   ? Eigen::Vector2d(qc(rng), qc(rng))
          : t % 3 == 1 ? Eigen::Vector2d(far + Eigen::Vector2d(off(rng), off(rng)))
                       : Eigen::Vector2d(0.5 * far + Eigen::Vector2d(off(rng), off(rng)));
      const Eigen::Vector2d q = p + Eigen::Vector2d(off(rng), off(rng)) * 0.1;
      check_point(grid, c, r, 0.0, p, q, t % 4 == 0 ? 0.0 : reach(rng));
    }
    // The outlier itself, from its own centre and from the cluster.
    EXPECT_EQ(near(grid, far, 0.0), (Indices{150}));
    EXPECT_EQ(bits(grid.nearest_surface(far)), bits(-r[150]));
    EXPECT_EQ(near(grid, {0.0, 0.0}, 2e6), brute_near(c, r, 0.0, {0.0, 0.0}, 2e6));
  }
}

// Far queries: (v - x0) / pitch once overflowed the int it was cast to (undefined; x86 gave
// INT_MIN, clamped to cell 0) at about 2^31 pitches, and from 4e8 m at a 0.2 m pitch
// nearest_surface() saw only column 0 and returned the wrong disc.
TEST(DiscGrid, QueriesBeyondTheIntRangeOfCells) {
  const Points c{{0.0, 0.0}, {10.0, 0.0}};
  const std::vector<double> r{0.1, 0.1};
  DiscGrid grid(0.05);  // two discs 10 m apart: the pitch widens to 0.2 m
  grid.build(c, r);
  for (const double x : {1e8, 4e8, 1e9, 1e10}) {
    const Eigen::Vector2d p(x, 0.0);
    SCOPED_TRACE(testing::Message() << "p.x = " << x);
    EXPECT_EQ(bits(grid.nearest_surface(p)), bits(brute_nearest(c, r, 0.0, p)));
    EXPECT_EQ(near(grid, p, x), brute_near(c, r, 0.0, p, x));
    EXPECT_EQ(along(grid, p, p, x), (Indices{0, 1}));
  }
}

TEST(DiscGrid, RebuildForgetsMovedDiscs) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> coord(-15.0, 15.0), rad(0.1, 5.0);
  DiscGrid grid(1.5);
  for (int round = 0; round < 4; ++round) {
    Points c(round % 2 ? 50 : 400);
    std::vector<double> r(c.size());
    for (std::size_t j = 0; j < c.size(); ++j) {
      c[j] = {coord(rng) + 10.0 * round, coord(rng) - 7.0 * round};
      r[j] = rad(rng);
    }
    grid.build(c, r);
    std::uniform_real_distribution<double> qc(-40.0, 60.0), reach(0.0, 4.0);
    for (int t = 0; t < 200; ++t) {
      const Eigen::Vector2d p(qc(rng), qc(rng) - 20.0);
      check_point(grid, c, r, 0.0, p, p + Eigen::Vector2d(3.0, -2.0), reach(rng));
    }
  }
}

}  // namespace
}  // namespace covsim
