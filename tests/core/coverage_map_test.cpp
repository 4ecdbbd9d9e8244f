#include "core/coverage_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

}  // namespace
}  // namespace covsim
