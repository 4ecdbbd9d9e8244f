#include "covsim/core/coverage_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "covsim/core/coverage_law.hpp"

namespace covsim {
namespace {

std::shared_ptr<const std::vector<std::uint8_t>> mask_for(const Grid& g,
                                                          const std::vector<Obstacle>& o) {
  return std::make_shared<const std::vector<std::uint8_t>>(domain_mask(g, o));
}

TEST(Grid, CellCentresAndCounts) {
  const Grid g = make_grid(Domain{-1.0, 2.0, 4.0, 4.5}, 0.05);
  EXPECT_EQ(g.nx, 100);
  EXPECT_EQ(g.ny, 50);
  EXPECT_DOUBLE_EQ(g.centre_x(0), -0.975);
  EXPECT_DOUBLE_EQ(g.centre_y(49), 4.475);
  EXPECT_THROW(make_grid(Domain{0, 0, 1.03, 1}, 0.05), std::invalid_argument);
  EXPECT_THROW(make_grid(Domain{0, 0, 1, 1}, 0.0), std::invalid_argument);
}

TEST(Grid, ObstacleCellsAreNotInTheDomain) {
  const Grid g = make_grid(Domain{0, 0, 10, 10}, 0.05);
  const std::vector<std::uint8_t> m = domain_mask(g, {Obstacle{{5.0, 5.0}, 1.0, 1.0}});
  std::int64_t outside = 0;
  for (int iy = 0; iy < g.ny; ++iy) {
    for (int ix = 0; ix < g.nx; ++ix) {
      const double d = std::hypot(g.centre_x(ix) - 5.0, g.centre_y(iy) - 5.0);
      EXPECT_EQ(m[g.index(ix, iy)] == 0, d < 1.0);
      outside += m[g.index(ix, iy)] == 0;
    }
  }
  EXPECT_NEAR(static_cast<double>(outside) * g.cell_area(), 3.14159, 0.02);
}

TEST(CoverageMap, IncrementalSumsMatchARescan) {
  const Grid g = make_grid(Domain{0, 0, 4, 3}, 0.1);
  CoverageMap m(g, mask_for(g, {Obstacle{{2.0, 1.5}, 0.5, 1.0}}), 0.7);
  EXPECT_EQ(m.uncovered_cells(), m.domain_cells());
  // C* as single precision sees it (0.7f), so that the kernel and the map agree on 'covered'.
  EXPECT_NEAR(m.error(),
              std::pow(static_cast<double>(0.7f), 3) * static_cast<double>(m.domain_cells()) *
                  g.cell_area(),
              1e-12);
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int> ix(0, g.nx - 10), iy(0, g.ny - 1);
  std::uniform_real_distribution<float> inc(0.0f, 0.05f);
  for (int step = 0; step < 400; ++step) {
    FootprintPatch p;
    for (int r = 0; r < 3; ++r) {
      p.iy.push_back(iy(rng));
      p.ix0.push_back(ix(rng));
      p.count.push_back(10);
      p.offset.push_back(static_cast<int>(p.dq.size()));
      for (int k = 0; k < 10; ++k) p.dq.push_back(inc(rng));
    }
    m.deposit(p);
  }
  const double e = m.error(), hp = m.hprime_integral();
  const std::int64_t unc = m.uncovered_cells();
  EXPECT_LT(unc, m.domain_cells());
  m.recompute_sums();
  // The increments are summed in single-precision lanes: agreement to ~1e-7 relative.
  EXPECT_NEAR(e, m.error(), 1e-6 * m.error());
  EXPECT_NEAR(hp, m.hprime_integral(), 1e-6 * m.hprime_integral());
  EXPECT_EQ(unc, m.uncovered_cells());
  // Obstacle cells never change.
  EXPECT_EQ(m.at(20, 15), 0.0f);
}

// A tiled map must be the dense map in another layout: same cell values, and the same sums to
// the last bit, step after step.
void expect_same(const CoverageMap& tiled, const CoverageMap& dense) {
  ASSERT_EQ(tiled.error(), dense.error());
  ASSERT_EQ(tiled.hprime_integral(), dense.hprime_integral());
  ASSERT_EQ(tiled.uncovered_cells(), dense.uncovered_cells());
  ASSERT_EQ(tiled.domain_cells(), dense.domain_cells());
}

TEST(CoverageMap, TiledDepositsMatchDenseOnesBitForBit) {
  // 150 x 130 cells: the last block of a row is partial.
  const Grid g = make_grid(Domain{0, 0, 15, 13}, 0.1);
  const auto mask = mask_for(g, {Obstacle{{6.4, 6.4}, 1.0, 1.0}});
  CoverageMap dense(g, mask, 0.7);
  CoverageMap tiled(g, mask, 0.7, CoverageMap::Tracking::errors, CoverageMap::Layout::tiled);
  expect_same(tiled, dense);
  EXPECT_EQ(tiled.allocated_cells(), 0u);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> len(1, 90), pick(0, 3);
  std::uniform_real_distribution<float> inc(0.0f, 0.08f);
  // Row starts at D's edges, just before and at block edges, and anywhere.
  auto start = [&](int n, int last) {
    std::uniform_int_distribution<int> tile(0, last / CoverageMap::kBlock);
    std::uniform_int_distribution<int> any(0, last);
    switch (pick(rng)) {
      case 0:
        return n > last ? 0 : std::uniform_int_distribution<int>(0, 1)(rng) * (last - n + 1);
      case 1:
        return std::max(0, tile(rng) * CoverageMap::kBlock - 3);
      case 2:
        return tile(rng) * CoverageMap::kBlock;
      default:
        return any(rng);
    }
  };
  for (int step = 0; step < 300; ++step) {
    FootprintPatch p;
    const int rows = std::uniform_int_distribution<int>(1, 6)(rng);
    for (int r = 0; r < rows; ++r) {
      const int iy = std::min(g.ny - 1, start(1, g.ny - 1));
      int ix0 = start(len(rng), g.nx - 1);
      const int n = std::min(len(rng), g.nx - ix0);
      p.iy.push_back(iy);
      p.ix0.push_back(ix0);
      p.count.push_back(n);
      p.offset.push_back(static_cast<int>(p.dq.size()));
      for (int k = 0; k < n; ++k) p.dq.push_back(mask->at(g.index(ix0 + k, iy)) ? inc(rng) : 0.0f);
    }
    dense.deposit(p);
    tiled.deposit(p);
    expect_same(tiled, dense);
  }
  EXPECT_EQ(tiled.to_dense(), dense.values());
  EXPECT_EQ(tiled.values(), dense.values());
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) ASSERT_EQ(tiled.at(ix, iy), dense.at(ix, iy));
  tiled.recompute_sums();
  dense.recompute_sums();
  expect_same(tiled, dense);
}

TEST(CoverageMap, TiledFootprintPassesMatchDenseOnesBitForBit) {
  const SensingParams sp{3.0, 0.5235987755982988};
  const CoverageParams cp{0.7, 0.3, 1.0};
  const Grid g = make_grid(Domain{-2, 1, 13, 14}, 0.05);  // 300 x 260 cells
  const auto mask = mask_for(g, {Obstacle{{4.0, 7.0}, 0.8, 1.0}});
  CoverageMap dense(g, mask, cp.c_star);
  CoverageMap tiled(g, mask, cp.c_star, CoverageMap::Tracking::errors, CoverageMap::Layout::tiled);
  std::mt19937_64 rng(3);
  // Poses anywhere, and on and beyond D's edges (footprints clipped by the grid).
  std::uniform_real_distribution<double> x(-3.0, 14.0), y(0.0, 15.0), th(-kPi, kPi);
  FootprintPatch pd, pt;
  Pose q{x(rng), y(rng), th(rng)};
  for (int step = 0; step < 400; ++step) {
    // Mostly small moves, so that cells are revisited and reach C*; now and then a jump.
    if (step % 25 == 0) {
      q = Pose{x(rng), y(rng), th(rng)};
    } else {
      q.theta += 0.3;
      q.x += 0.2 * std::cos(q.theta);
      q.y += 0.2 * std::sin(q.theta);
    }
    const FootprintSums a = footprint_pass(sp, cp, q, 0.5, dense, nullptr, pd);
    const FootprintSums b = footprint_pass(sp, cp, q, 0.5, tiled, nullptr, pt);
    ASSERT_EQ(a.a1, b.a1);
    ASSERT_EQ(a.a2, b.a2);
    ASSERT_EQ(a.hS, b.hS);
    ASSERT_EQ(a.cells_evaluated, b.cells_evaluated);
    ASSERT_EQ(a.cells_inside, b.cells_inside);
    expect_same(tiled, dense);
    // The law against another (dense) map, as with the global law.
    const FootprintSums c = footprint_pass(sp, cp, q, 0.0, dense, &tiled, pd);
    const FootprintSums d = footprint_pass(sp, cp, q, 0.0, tiled, &dense, pt);
    ASSERT_EQ(c.a1, d.a1);
    ASSERT_EQ(c.hS, d.hS);
  }
  EXPECT_LT(dense.uncovered_cells(), dense.domain_cells());
  EXPECT_EQ(tiled.to_dense(), dense.values());
}

TEST(CoverageMap, TilesFollowTheAreaSeenNotTheDomain) {
  const SensingParams sp{6.0, 0.5235987755982988};
  const CoverageParams cp{0.7, 0.3, 1.0};
  // 250 x 250 m at 0.05 m: 25 M cells, 100 MB as a dense float map.
  const Grid g = make_grid(Domain{0, 0, 250, 250}, 0.05);
  const auto mask = mask_for(g, {});
  CoverageMap m(g, mask, cp.c_star, CoverageMap::Tracking::errors, CoverageMap::Layout::tiled);
  const double e0 = m.error();
  FootprintPatch p;
  // A robot that circles in the corner: its footprint stays within 12.2 m of the origin, so
  // it reaches 244 rows and at most 4 blocks of 64 cells (3.2 m) of each.
  for (int step = 0; step < 200; ++step) {
    const double a = 0.05 * step;
    footprint_pass(sp, cp, Pose{4.0 + 2.0 * std::cos(a), 4.0 + 2.0 * std::sin(a), a}, 0.1, m,
                   nullptr, p);
  }
  EXPECT_GT(m.allocated_cells(), 0u);
  EXPECT_LE(m.allocated_cells(), 244u * 256u);
  EXPECT_LT(m.error(), e0);
  // Cells never seen hold 0, and e counts them as such.
  EXPECT_EQ(m.at(g.nx - 1, g.ny - 1), 0.0f);
  const double e = m.error();
  m.recompute_sums();
  EXPECT_NEAR(e, m.error(), 1e-9 * e);
}

TEST(CoverageMap, OnlyAnAgentsMapIsTiled) {
  const Grid g = make_grid(Domain{0, 0, 4, 3}, 0.1);
  EXPECT_THROW(CoverageMap(g, mask_for(g, {}), 0.7, CoverageMap::Tracking::coverage_only,
                           CoverageMap::Layout::tiled),
               std::invalid_argument);
  EXPECT_EQ(CoverageMap(g, mask_for(g, {}), 0.7).allocated_cells(), 0u);
}

}  // namespace
}  // namespace covsim
