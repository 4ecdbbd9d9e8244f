// UncoveredSearch against the full-map scan it replaces: candidates are the uncovered cells
// (in D, Q < C* as single precision sees it) of 4-connected uncovered regions of at least
// min_cells cells; nearest() the first candidate `accept` takes in order of (squared
// distance to the cell centre, index), asking `accept` about the same cells in the same
// order; all() every candidate by index. Random maps on grids that are not multiples of the
// 32-cell block, with specks below min_cells and obstacles, searched again and again as Q grows
// (the blocks remembered as done).
#include "covsim/core/uncovered_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "covsim/core/coverage_map.hpp"

namespace covsim {
namespace {

using Cells = std::vector<std::size_t>;

std::shared_ptr<const std::vector<std::uint8_t>> mask_for(const Grid& g,
                                                          const std::vector<Obstacle>& o) {
  return std::make_shared<const std::vector<std::uint8_t>>(domain_mask(g, o));
}

// Adds inc[k] to Q of every cell k: one patch row per grid row. Obstacle cells get none.
void add(CoverageMap& m, const std::vector<float>& inc) {
  const Grid& g = m.grid();
  FootprintPatch p;
  for (int iy = 0; iy < g.ny; ++iy) {
    p.iy.push_back(iy);
    p.ix0.push_back(0);
    p.count.push_back(g.nx);
    p.offset.push_back(static_cast<int>(g.index(0, iy)));
  }
  p.dq = inc;
  for (std::size_t k = 0; k < inc.size(); ++k)
    if (!m.mask()[k]) p.dq[k] = 0.0f;
  m.deposit(p);
}

// The full-map scan: uncovered cells, 4-connected regions by flood fill, regions of at least
// min_cells (at least 1) kept, by index.
struct Reference {
  std::vector<std::uint8_t> uncovered;
  Cells candidates;
};

Reference reference(const CoverageMap& m, std::size_t min_cells) {
  min_cells = std::max<std::size_t>(1, min_cells);
  const Grid& g = m.grid();
  const float c = static_cast<float>(m.c_star());
  const std::size_t n = m.values().size();
  Reference r;
  r.uncovered.resize(n);
  for (std::size_t k = 0; k < n; ++k) r.uncovered[k] = m.mask()[k] && m.values()[k] < c;
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::uint8_t> keep(n, 0);
  Cells region, stack;
  for (std::size_t k = 0; k < n; ++k) {
    if (!r.uncovered[k] || seen[k]) continue;
    region.clear();
    stack.assign(1, k);
    seen[k] = 1;
    while (!stack.empty()) {
      const std::size_t cell = stack.back();
      stack.pop_back();
      region.push_back(cell);
      const int ix = static_cast<int>(cell % static_cast<std::size_t>(g.nx));
      const int iy = static_cast<int>(cell / static_cast<std::size_t>(g.nx));
      const int nb[4][2] = {{ix - 1, iy}, {ix + 1, iy}, {ix, iy - 1}, {ix, iy + 1}};
      for (const auto& [jx, jy] : nb) {
        if (jx < 0 || jy < 0 || jx >= g.nx || jy >= g.ny) continue;
        const std::size_t j = g.index(jx, jy);
        if (!r.uncovered[j] || seen[j]) continue;
        seen[j] = 1;
        stack.push_back(j);
      }
    }
    if (region.size() >= min_cells)
      for (std::size_t cell : region) keep[cell] = 1;
  }
  for (std::size_t k = 0; k < n; ++k)
    if (keep[k]) r.candidates.push_back(k);
  return r;
}

double dist2(const Grid& g, std::size_t k, const Eigen::Vector2d& from) {
  const int ix = static_cast<int>(k % static_cast<std::size_t>(g.nx));
  const int iy = static_cast<int>(k / static_cast<std::size_t>(g.nx));
  return (Eigen::Vector2d(g.centre_x(ix), g.centre_y(iy)) - from).squaredNorm();
}

// Every candidate sorted by (distance^2, index), then the first that accept takes.
std::optional<std::size_t> reference_nearest(const Grid& g, const Cells& candidates,
                                             const Eigen::Vector2d& from,
                                             const std::function<bool(std::size_t)>& accept) {
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(candidates.size());
  for (std::size_t k : candidates) order.emplace_back(dist2(g, k, from), k);
  std::sort(order.begin(), order.end());
  for (const auto& entry : order)
    if (accept(entry.second)) return entry.second;
  return std::nullopt;
}

// Accept rules that reject the first candidates; each logs the cells it is asked about.
enum class Rule { any, even_ix, fifth_call, sixtieth_call, none, beyond_3m };
constexpr Rule kRules[] = {Rule::any,           Rule::even_ix, Rule::fifth_call,
                           Rule::sixtieth_call, Rule::none,    Rule::beyond_3m};

struct Acceptor {
  Rule rule;
  const Grid* g;
  Eigen::Vector2d from;
  Cells asked;
  bool operator()(std::size_t k) {
    asked.push_back(k);
    switch (rule) {
      case Rule::any:
        return true;
      case Rule::even_ix:
        return k % static_cast<std::size_t>(g->nx) % 2 == 0;
      case Rule::fifth_call:
        return asked.size() == 5;
      case Rule::sixtieth_call:
        return asked.size() == 60;
      case Rule::none:
        return false;
      case Rule::beyond_3m:
        return dist2(*g, k, from) > 9.0;
    }
    return false;
  }
};

// nearest() from `from` under every rule, against the reference, answers and questions both.
void check_nearest(UncoveredSearch& search, const CoverageMap& m, const Reference& ref,
                   const Eigen::Vector2d& from) {
  const Grid& g = m.grid();
  for (Rule rule : kRules) {
    SCOPED_TRACE(testing::Message() << "from (" << from.x() << ", " << from.y() << "), rule "
                                    << static_cast<int>(rule));
    Acceptor a{rule, &g, from, {}}, b{rule, &g, from, {}};
    const std::optional<std::size_t> got =
        search.nearest(from, [&](std::size_t k) { return a(k); });
    const std::optional<std::size_t> want =
        reference_nearest(g, ref.candidates, from, [&](std::size_t k) { return b(k); });
    EXPECT_EQ(got, want);
    EXPECT_EQ(a.asked, b.asked) << "accept asked about other cells, or in another order";
  }
}

void check_all(UncoveredSearch& search, const Reference& ref) {
  Cells out{7, 7, 7};  // stale content must be replaced
  search.all(out);
  EXPECT_EQ(out, ref.candidates);
}

void check_uncovered(const UncoveredSearch& search, const Reference& ref) {
  std::size_t wrong = 0;
  for (std::size_t k = 0; k < ref.uncovered.size(); ++k)
    wrong += search.uncovered(k) != static_cast<bool>(ref.uncovered[k]);
  EXPECT_EQ(wrong, 0u);
}

// A random pattern of increments on an empty map (Q = 0): mostly covered (exactly C* as
// float, the boundary), with uncovered blobs, a noisy patch of regions of every size, and
// specks of one to three cells. Uncovered cells get a value just below C* or well below it.
std::vector<float> random_pattern(const Grid& g, float c, std::mt19937_64& rng) {
  const std::size_t n = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  std::vector<std::uint8_t> unc(n, 0);
  std::uniform_int_distribution<int> ix(0, g.nx - 1), iy(0, g.ny - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Blobs: a dozen discs of 0.5 to 8 cells radius per 7000 cells, the first 14 to 24.
  const int blobs = 1 + static_cast<int>(12 * n / 7000);
  for (int b = 0; b < blobs; ++b) {
    const int cx = ix(rng), cy = iy(rng);
    const double r = b == 0 ? 14.0 + 10.0 * u(rng) : 0.5 + 7.5 * u(rng);
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x)
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) unc[g.index(x, y)] = 1;
  }
  // A noisy rectangle: each cell uncovered with probability 0.45 (near percolation).
  const int nx0 = ix(rng), ny0 = iy(rng);
  for (int y = ny0; y < std::min(g.ny, ny0 + 40); ++y)
    for (int x = nx0; x < std::min(g.nx, nx0 + 50); ++x)
      if (u(rng) < 0.45) unc[g.index(x, y)] = 1;
  // Specks: one cell, or a short row or column of two or three.
  for (int s = 0; s < 60; ++s) {
    const int x = ix(rng), y = iy(rng);
    const int len = 1 + s % 3;
    for (int i = 0; i < len; ++i) {
      const int jx = s % 2 ? x + i : x, jy = s % 2 ? y : y + i;
      if (jx < g.nx && jy < g.ny) unc[g.index(jx, jy)] = 1;
    }
  }
  std::vector<float> inc(n);
  const float just_below = std::nextafter(c, 0.0f);
  for (std::size_t k = 0; k < n; ++k)
    inc[k] = !unc[k] ? c : u(rng) < 0.3 ? just_below : static_cast<float>(u(rng)) * 0.5f * c;
  return inc;
}

// Increments that cover more (Q only grows): a disc of up to 20 cells radius covered
// whole, and a fifth of the other cells nudged up to C* (which splits regions into specks).
std::vector<float> more_cover(const CoverageMap& m, std::mt19937_64& rng) {
  const Grid& g = m.grid();
  const float c = static_cast<float>(m.c_star());
  const std::size_t n = m.values().size();
  std::vector<float> inc(n, 0.0f);
  std::uniform_int_distribution<int> ix(0, g.nx - 1), iy(0, g.ny - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int cx = ix(rng), cy = iy(rng);
  const double r = 20.0 * u(rng);
  for (int y = 0; y < g.ny; ++y) {
    for (int x = 0; x < g.nx; ++x) {
      const std::size_t k = g.index(x, y);
      const bool disc = (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r;
      if (m.values()[k] < c && (disc || u(rng) < 0.2)) inc[k] = c;  // Q + C* >= C*
    }
  }
  return inc;
}

// `from` points: random inside D, up to 5 m outside it, far away, on cell centres (ties of
// distance), on cell corners and on block corners.
std::vector<Eigen::Vector2d> froms(const Grid& g, std::mt19937_64& rng) {
  const double w = g.nx * g.h, hgt = g.ny * g.h;
  std::uniform_real_distribution<double> x(g.xmin, g.xmin + w), y(g.ymin, g.ymin + hgt);
  std::uniform_real_distribution<double> xo(g.xmin - 5.0, g.xmin + w + 5.0),
      yo(g.ymin - 5.0, g.ymin + hgt + 5.0);
  std::uniform_int_distribution<int> ix(0, g.nx - 1), iy(0, g.ny - 1);
  std::vector<Eigen::Vector2d> out{
      {x(rng), y(rng)},
      {x(rng), y(rng)},
      {xo(rng), yo(rng)},
      {g.xmin - 3.0, y(rng)},
      {g.xmin + w + 0.7, g.ymin + hgt + 2.0},
      {g.xmin - 1e4, g.ymin + 2e4},
      {g.centre_x(ix(rng)), g.centre_y(iy(rng))},
      {g.xmin + ix(rng) * g.h, g.ymin + iy(rng) * g.h},
      {g.xmin + 32 * g.h, g.ymin + 32 * g.h},
  };
  return out;
}

struct Case {
  Domain d;
  double h;
  std::vector<Obstacle> obstacles;
  std::size_t min_cells;
  double c_star;
};

// What a case went through, so that a test can tell it exercised the search.
struct Seen {
  std::size_t candidates = 0;   ///< over every round
  std::size_t specks = 0;       ///< uncovered cells of D in regions below min_cells
  std::size_t done_blocks = 0;  ///< 32 x 32 blocks without an uncovered cell, rounds 1 on
};

Seen run_case(const Case& cs, std::uint64_t seed) {
  const Grid g = make_grid(cs.d, cs.h);
  SCOPED_TRACE(testing::Message() << g.nx << " x " << g.ny << " cells, min_cells " << cs.min_cells
                                  << ", seed " << seed);
  CoverageMap m(g, mask_for(g, cs.obstacles), cs.c_star, CoverageMap::Tracking::coverage_only);
  std::mt19937_64 rng(seed);
  UncoveredSearch search(cs.min_cells);
  Seen seen;
  for (int round = 0; round < 9; ++round) {
    SCOPED_TRACE(testing::Message() << "round " << round);
    const Reference ref = reference(m, cs.min_cells);
    seen.candidates += ref.candidates.size();
    for (std::size_t k = 0; k < ref.uncovered.size(); ++k)
      seen.specks +=
          ref.uncovered[k] && !std::binary_search(ref.candidates.begin(), ref.candidates.end(), k);
    for (int by = 0; round > 0 && by * 32 < g.ny; ++by) {
      for (int bx = 0; bx * 32 < g.nx; ++bx) {
        bool any = false;
        for (int iy = by * 32; iy < std::min(g.ny, by * 32 + 32); ++iy)
          for (int ix = bx * 32; ix < std::min(g.nx, bx * 32 + 32); ++ix)
            any = any || ref.uncovered[g.index(ix, iy)];
        seen.done_blocks += !any;
      }
    }
    search.begin(m);
    check_uncovered(search, ref);
    // all() before or after nearest(): the floods of one must not spoil the other.
    if (round % 2) check_all(search, ref);
    for (const Eigen::Vector2d& from : froms(g, rng)) check_nearest(search, m, ref, from);
    check_all(search, ref);
    check_nearest(search, m, ref, {g.centre_x(g.nx / 2), g.centre_y(g.ny / 3)});
    // Round 0 searches the empty map (all of D uncovered), then the pattern comes.
    add(m, round == 0 ? random_pattern(g, static_cast<float>(cs.c_star), rng) : more_cover(m, rng));
  }
  return seen;
}

void expect_exercised(const Seen& seen, std::size_t min_cells) {
  EXPECT_GT(seen.candidates, 0u);
  if (min_cells > 1) {
    EXPECT_GT(seen.specks, 0u);
  }
  EXPECT_GT(seen.done_blocks, 0u);
}

TEST(UncoveredSearch, MatchesAFullScanOnRandomMaps100x70) {
  // 100 x 70 cells: blocks of 32 leave a 4 x 6 remainder.
  const Domain d{-4.0, -2.0, 6.0, 5.0};
  const std::vector<Obstacle> obs{
      {{0.0, 1.0}, 1.2, 1.0}, {{4.5, 4.0}, 0.6, 1.0}, {{-3.5, -1.5}, 0.4, 1.0}};
  for (std::size_t min_cells : std::initializer_list<std::size_t>{0, 1, 4, 30})
    expect_exercised(run_case({d, 0.1, obs, min_cells, 0.7}, 100 + min_cells), min_cells);
}

TEST(UncoveredSearch, MatchesAFullScanOnRandomMaps200x150) {
  // 200 x 150 cells: 7 x 5 blocks, the last ones partial.
  const Domain d{1.0, 2.0, 11.0, 9.5};
  const std::vector<Obstacle> obs{
      {{3.0, 4.0}, 0.8, 1.0}, {{9.0, 8.0}, 1.5, 1.0}, {{6.1, 2.2}, 0.3, 1.0}};
  for (std::size_t min_cells : std::initializer_list<std::size_t>{2, 12, 200})
    expect_exercised(run_case({d, 0.05, obs, min_cells, 1.0}, 200 + min_cells), min_cells);
}

TEST(UncoveredSearch, MatchesAFullScanOnOddGrids) {
  // Smaller than one block, one row across two blocks, exact multiples of the block.
  run_case({Domain{0.0, 0.0, 0.5, 0.3}, 0.1, {}, 2, 0.7}, 301);
  run_case({Domain{0.0, 0.0, 3.3, 0.1}, 0.1, {}, 3, 0.7}, 302);
  run_case({Domain{-3.2, -3.2, 3.2, 3.2}, 0.1, {{{0.0, 0.0}, 1.0, 1.0}}, 5, 0.7}, 303);
}

TEST(UncoveredSearch, RegionsAreFourConnectedAndObstaclesSplitThem) {
  // 8 x 4 cells of 1 m, C* = 1, min_cells 3. Uncovered (.), covered (#), obstacle (o):
  //   iy 3: . # # # . . # .
  //   iy 2: # . # # # # # .
  //   iy 1: # # . # . o . #
  //   iy 0: # # # . . o . .
  // The diagonal chain (0,3) (1,2) (2,1) (3,0) does not connect: three specks, and (3,0) in
  // the L (3,0) (4,0) (4,1) of 3; (6,0) (7,0) (6,1) is an L of 3 split from it by the
  // obstacle; (4,3) (5,3) and (7,2) (7,3) are pairs.
  const Grid g = make_grid(Domain{0.0, 0.0, 8.0, 4.0}, 1.0);
  CoverageMap m(g, mask_for(g, {Obstacle{{5.5, 0.9}, 0.7, 1.0}}), 1.0,
                CoverageMap::Tracking::coverage_only);
  ASSERT_EQ(m.mask()[g.index(5, 0)], 0);
  ASSERT_EQ(m.mask()[g.index(5, 1)], 0);
  ASSERT_EQ(m.domain_cells(), 30);
  const char* rows[4] = {"###..o..", "##.#.o.#", "#.#####.", ".###..#."};
  std::vector<float> inc(g.index(0, g.ny));
  for (int iy = 0; iy < 4; ++iy)
    for (int ix = 0; ix < 8; ++ix) inc[g.index(ix, iy)] = rows[iy][ix] == '#' ? 1.0f : 0.25f;
  add(m, inc);
  const Cells want{g.index(3, 0), g.index(4, 0), g.index(6, 0),
                   g.index(7, 0), g.index(4, 1), g.index(6, 1)};  // by index
  ASSERT_EQ(reference(m, 3).candidates, want);
  UncoveredSearch search(3);
  search.begin(m);
  EXPECT_EQ(search.nearest({0.5, 3.5}, [](std::size_t) { return true; }), g.index(3, 0));
  EXPECT_EQ(search.nearest({8.0, 0.0}, [](std::size_t) { return true; }), g.index(7, 0));
  Cells out;
  search.all(out);
  EXPECT_EQ(out, want);
  // min_cells 2 adds the pairs; 1 every uncovered cell of D.
  UncoveredSearch two(2), one(1);
  two.begin(m);
  one.begin(m);
  two.all(out);
  EXPECT_EQ(out, reference(m, 2).candidates);
  EXPECT_EQ(out.size(), 10u);
  one.all(out);
  EXPECT_EQ(out.size(), 13u);
  EXPECT_FALSE(one.uncovered(g.index(5, 0)));  // Q = 0 but not in D
}

TEST(UncoveredSearch, NothingToFind) {
  const Grid g = make_grid(Domain{0.0, 0.0, 10.0, 7.0}, 0.1);  // 100 x 70
  CoverageMap m(g, mask_for(g, {Obstacle{{5.0, 3.5}, 1.0, 1.0}}), 0.7,
                CoverageMap::Tracking::coverage_only);
  UncoveredSearch search(10);
  int asked = 0;
  const auto count = [&](std::size_t) {
    ++asked;
    return false;
  };
  const auto count_and_accept = [&](std::size_t) {
    ++asked;
    return true;
  };
  Cells out;
  // Everything uncovered, nothing accepted: every candidate asked about once.
  search.begin(m);
  EXPECT_EQ(search.nearest({5.0, 3.5}, count), std::nullopt);
  EXPECT_EQ(asked, m.domain_cells());
  // Only specks (single cells on a lattice of 3): below min_cells, nothing is a candidate.
  std::vector<float> inc(g.index(0, g.ny), 0.7f);
  for (int iy = 0; iy < g.ny; iy += 3)
    for (int ix = 0; ix < g.nx; ix += 3) inc[g.index(ix, iy)] = 0.0f;
  add(m, inc);
  search.begin(m);
  asked = 0;
  EXPECT_EQ(search.nearest({5.0, 3.5}, count_and_accept), std::nullopt);
  EXPECT_EQ(asked, 0);
  search.all(out);
  EXPECT_EQ(out, Cells{});
  // Everything covered: nothing, from inside D or far outside it.
  std::fill(inc.begin(), inc.end(), 0.0f);
  for (int iy = 0; iy < g.ny; iy += 3)
    for (int ix = 0; ix < g.nx; ix += 3) inc[g.index(ix, iy)] = 0.7f;
  add(m, inc);
  ASSERT_EQ(m.uncovered_cells(), 0);
  for (int again = 0; again < 2; ++again) {  // the second time every block is known done
    search.begin(m);
    EXPECT_EQ(search.nearest({5.0, 3.5}, count_and_accept), std::nullopt);
    EXPECT_EQ(search.nearest({-1e3, 50.0}, count_and_accept), std::nullopt);
    EXPECT_EQ(asked, 0);
    search.all(out);
    EXPECT_EQ(out, Cells{});
  }
}

TEST(UncoveredSearch, OneSearchOverSeveralMaps) {
  // The supervisor keeps one search; begin() on another map must forget the first one's
  // blocks done and cell states.
  const Grid ga = make_grid(Domain{0.0, 0.0, 10.0, 7.0}, 0.1);   // 100 x 70
  const Grid gb = make_grid(Domain{0.0, 0.0, 10.0, 7.5}, 0.05);  // 200 x 150
  CoverageMap a(ga, mask_for(ga, {}), 0.7, CoverageMap::Tracking::coverage_only);
  CoverageMap b(gb, mask_for(gb, {}), 0.7, CoverageMap::Tracking::coverage_only);
  CoverageMap a2(ga, mask_for(ga, {}), 0.7, CoverageMap::Tracking::coverage_only);
  std::mt19937_64 rng(401);
  add(a, random_pattern(ga, 0.7f, rng));
  add(b, random_pattern(gb, 0.7f, rng));
  // a2: same grid as a, a different pattern, left less covered.
  add(a2, random_pattern(ga, 0.7f, rng));
  UncoveredSearch search(4);
  for (const CoverageMap* m : {&a, &b, &a, &a2, &a, &b}) {
    const Reference ref = reference(*m, 4);
    search.begin(*m);
    check_uncovered(search, ref);
    for (const Eigen::Vector2d& from : froms(m->grid(), rng)) check_nearest(search, *m, ref, from);
    check_all(search, ref);
  }
}

}  // namespace
}  // namespace covsim
