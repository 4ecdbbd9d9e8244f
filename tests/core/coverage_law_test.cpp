#include "covsim/core/coverage_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "covsim/core/team.hpp"
#include "covsim/world/kinematic_world.hpp"

namespace covsim {
namespace {

const SensingParams kSensing{6.0, kPi / 6.0};
const CoverageParams kCoverage{0.7, 0.3, 1.0};

std::shared_ptr<const std::vector<std::uint8_t>> mask_for(const Grid& g,
                                                          const std::vector<Obstacle>& o) {
  return std::make_shared<const std::vector<std::uint8_t>>(domain_mask(g, o));
}

// Law integrals by brute force over every cell of the grid, in double precision.
FootprintSums reference_sums(const CoverageMap& m, const Pose& q) {
  FootprintSums s;
  const Grid& g = m.grid();
  for (int iy = 0; iy < g.ny; ++iy) {
    for (int ix = 0; ix < g.nx; ++ix) {
      if (!m.mask()[g.index(ix, iy)]) continue;
      const SensingValue v = sensing_with_gradient(kSensing, q, {g.centre_x(ix), g.centre_y(iy)});
      if (v.S <= 0.0) continue;
      const double rho = std::hypot(g.centre_x(ix) - q.x, g.centre_y(iy) - q.y);
      const double w = std::max(0.0, m.c_star() - static_cast<double>(m.at(ix, iy)));
      const double hp = 3.0 * w * w;
      if (rho > g.h) {
        s.a1 += hp * (v.dS_dq[0] * std::cos(q.theta) + v.dS_dq[1] * std::sin(q.theta));
        s.a2 += hp * v.dS_dq[2];
      }
      s.hS += hp * v.S;
      ++s.cells_inside;
    }
  }
  s.a1 *= g.cell_area();
  s.a2 *= g.cell_area();
  s.hS *= g.cell_area();
  return s;
}

// A map with a non-uniform coverage history, so that the law's integrals are far from zero.
CoverageMap textured_map(const Grid& g, const std::vector<Obstacle>& obstacles) {
  CoverageMap m(g, mask_for(g, obstacles), kCoverage.c_star);
  FootprintPatch scratch;
  for (int k = 0; k < 40; ++k) {
    const Pose q{2.0 + 0.3 * k, 3.0 + 0.1 * k, 0.05 * k};
    footprint_pass(kSensing, kCoverage, q, 0.5, m, nullptr, scratch);
  }
  return m;
}

TEST(FootprintPass, MatchesABruteForceQuadrature) {
  const Grid g = make_grid(Domain{0, 0, 20, 16}, 0.05);
  const std::vector<Obstacle> obstacles{Obstacle{{12.0, 9.0}, 1.0, 1.0}};
  const CoverageMap textured = textured_map(g, obstacles);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> ux(-2.0, 22.0), uy(-2.0, 18.0), ut(-kPi, kPi);
  FootprintPatch patch;
  for (int k = 0; k < 25; ++k) {
    const Pose q{ux(rng), uy(rng), ut(rng)};
    CoverageMap m = textured;
    const FootprintSums ref = reference_sums(m, q);
    const FootprintSums fast = footprint_pass(kSensing, kCoverage, q, 0.01, m, nullptr, patch);
    const double scale_u = std::abs(ref.a1) + 1e-3 * (std::abs(ref.hS) + 1e-9);
    EXPECT_NEAR(fast.a1, ref.a1, 2e-4 * scale_u + 1e-9)
        << "pose " << q.x << "," << q.y << "," << q.theta;
    EXPECT_NEAR(fast.a2, ref.a2, 2e-4 * std::abs(ref.a2) + 1e-6 * std::abs(ref.hS) + 1e-9);
    EXPECT_NEAR(fast.hS, ref.hS, 1e-4 * std::abs(ref.hS) + 1e-9);
    EXPECT_GE(fast.cells_visited, fast.cells_evaluated);
    EXPECT_GE(fast.cells_evaluated, fast.cells_inside);
    // The pass visits little more than the sector: its area is alpha R^2.
    EXPECT_LT(static_cast<double>(fast.cells_visited) * g.cell_area(), kSensing.alpha * 36.0 * 1.2);
    // The patch holds S dt at each inside cell.
    for (std::size_t r = 0; r < patch.iy.size(); ++r) {
      for (int c = 0; c < patch.count[r]; ++c) {
        const int ix = patch.ix0[r] + c;
        const double s = sensing(kSensing, q, {g.centre_x(ix), g.centre_y(patch.iy[r])});
        const bool in_d = m.mask()[g.index(ix, patch.iy[r])] != 0;
        // Single precision: C1 = R^2 - rho^2 loses ~1e-5 m^2 to cancellation near the arc.
        // A covered cell may sit in a skipped group of eight and get nothing.
        const double got = patch.dq[patch.offset[r] + c];
        const bool covered =
            textured.values()[g.index(ix, patch.iy[r])] >= static_cast<float>(kCoverage.c_star);
        if (!(covered && got == 0.0)) {
          EXPECT_NEAR(got, in_d ? s * 0.01 : 0.0, 1e-5 * 0.01);
        }
        // The own map was integrated in place.
        const std::size_t idx = g.index(ix, patch.iy[r]);
        EXPECT_EQ(m.values()[idx], textured.values()[idx] + patch.dq[patch.offset[r] + c]);
      }
    }
    // Its incremental sums agree with a rescan.
    const double e = m.error(), hp = m.hprime_integral();
    const std::int64_t unc = m.uncovered_cells();
    m.recompute_sums();
    EXPECT_NEAR(e, m.error(), 1e-6 * m.error());
    EXPECT_NEAR(hp, m.hprime_integral(), 1e-6 * m.hprime_integral());
    EXPECT_EQ(unc, m.uncovered_cells());
  }
}

TEST(FootprintPass, CountsTheSectorsCellsOnAFreshMap) {
  const Grid g = make_grid(Domain{0, 0, 20, 16}, 0.05);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ux(-2.0, 22.0), uy(-2.0, 18.0), ut(-kPi, kPi);
  FootprintPatch patch;
  for (int k = 0; k < 20; ++k) {
    CoverageMap m(g, mask_for(g, {Obstacle{{12.0, 9.0}, 1.0, 1.0}}), kCoverage.c_star);
    const Pose q{ux(rng), uy(rng), ut(rng)};
    const FootprintSums ref = reference_sums(m, q);
    const FootprintSums fast = footprint_pass(kSensing, kCoverage, q, 0.01, m, nullptr, patch);
    // Only groups of eight lying wholly in the obstacle are skipped on a fresh map.
    EXPECT_LE(fast.cells_evaluated, fast.cells_visited);
    EXPECT_GE(fast.cells_evaluated, fast.cells_visited * 9 / 10);  // 0 = 0 when the sector misses D
    // Cells on the sector's boundary may fall either way in single precision.
    EXPECT_NEAR(static_cast<double>(fast.cells_inside), static_cast<double>(ref.cells_inside), 4.0);
    // On a fresh map the integrand's positive and negative parts nearly cancel (spec 6, "a
    // degenerate start"): the float error scales with their size, about hS, not with a1.
    EXPECT_NEAR(fast.a1, ref.a1, 2e-4 * std::abs(ref.a1) + 2e-5 * ref.hS + 1e-9);
  }
}

TEST(FootprintPass, LawVanishesWhenTheFootprintIsCovered) {
  const Grid g = make_grid(Domain{0, 0, 12, 12}, 0.05);
  CoverageMap m(g, mask_for(g, {}), kCoverage.c_star);
  FootprintPatch all;
  for (int iy = 0; iy < g.ny; ++iy) {
    all.iy.push_back(iy);
    all.ix0.push_back(0);
    all.count.push_back(g.nx);
    all.offset.push_back(static_cast<int>(all.dq.size()));
    all.dq.insert(all.dq.end(), static_cast<std::size_t>(g.nx), 0.7f);  // exactly C* as float
  }
  m.deposit(all);
  FootprintPatch patch;
  const FootprintSums s =
      footprint_pass(kSensing, kCoverage, Pose{3.0, 4.0, 0.4}, 0.01, m, nullptr, patch);
  EXPECT_GT(s.cells_visited, 1000);
  EXPECT_EQ(s.cells_evaluated, 0);  // every group is covered: skipped
  EXPECT_EQ(s.a1, 0.0);
  EXPECT_EQ(s.a2, 0.0);
  const Command c = coverage_command(kCoverage, s);
  EXPECT_EQ(c.u, 0.0);
  EXPECT_EQ(c.omega, 0.0);
  EXPECT_EQ(m.uncovered_cells(), 0);
}

TEST(FootprintPass, ResultDoesNotDependOnThreadCount) {
  const Grid g = make_grid(Domain{0, 0, 25, 25}, 0.05);
  const std::vector<Pose> poses{
      {5, 5, 0.3}, {20, 5, 2.0}, {12, 12, -1.0}, {4, 20, -0.5}, {20, 20, 3.0}};
  CoverageTeam one(g, {}, poses.size(), kSensing, kCoverage, LawMap::own);
  CoverageTeam two(g, {}, poses.size(), kSensing, kCoverage, LawMap::own);
  std::vector<Pose> p1 = poses, p2 = poses;
  for (int step = 0; step < 50; ++step) {
    one.step(p1, 0.01, 1);
    two.step(p2, 0.01, 2);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      ASSERT_EQ(one.sums(i).a1, two.sums(i).a1);
      ASSERT_EQ(one.sums(i).a2, two.sums(i).a2);
      p1[i] = integrate_unicycle(p1[i], coverage_command(kCoverage, one.sums(i)), 0.01);
      p2[i] = integrate_unicycle(p2[i], coverage_command(kCoverage, two.sums(i)), 0.01);
    }
  }
  EXPECT_EQ(one.global_map().values(), two.global_map().values());
}

// Everything a run of team steps leaves: every sum of every step, and the maps' cells.
struct TeamTrace {
  std::vector<double> sums;
  std::vector<std::int64_t> counts;
  std::vector<float> cells;
};

TeamTrace trace_team(LawMap law, int threads, bool occlusion = false) {
  const Grid g = make_grid(Domain{0, 0, 20, 16}, 0.05);
  const std::vector<Obstacle> obstacles{{{9, 8}, 1.0, 1.0}, {{14, 4}, 0.7, 1.0}};
  std::vector<Pose> poses{{3, 3, 0.4}, {16, 4, 2.2}, {10, 12, -1.3}, {9.5, 8.2, 0.0}};
  CoverageTeam team(g, obstacles, poses.size(), kSensing, kCoverage, law);
  // Rows split into visible runs (the obstacles' and the robots' shadows): runs start and end
  // anywhere in a group of eight.
  if (occlusion) team.set_occlusion(obstacles, {true, 0.4, 0.3}, OcclusionUse::footprint);
  TeamTrace t;
  // dt large enough that many groups reach C* and are skipped, some halves of sixteen only.
  for (int step = 0; step < 60; ++step) {
    team.step(poses, 1.0, threads);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const FootprintSums& s = team.sums(i);
      t.sums.insert(t.sums.end(),
                    {s.a1, s.a2, s.hS, team.own_map(i).error(), team.own_map(i).hprime_integral()});
      t.counts.insert(t.counts.end(), {s.cells_visited, s.cells_evaluated, s.cells_inside,
                                       team.own_map(i).uncovered_cells()});
      poses[i].theta = wrap_angle(poses[i].theta + 0.02 * static_cast<double>(i + 1));
      poses[i].x += 0.01 * std::cos(poses[i].theta);
      poses[i].y += 0.01 * std::sin(poses[i].theta);
    }
    t.counts.push_back(team.global_map().uncovered_cells());
  }
  t.cells = team.global_map().values();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::vector<float> own = team.own_map(i).to_dense();
    t.cells.insert(t.cells.end(), own.begin(), own.end());
  }
  return t;
}

// The AVX-512 (sixteen lanes), AVX2 and SSE2 builds of the per-cell loop give the same bits,
// with either law map, with and without occlusion, and on 1 or 2 threads; a build this CPU
// lacks is left out.
TEST(FootprintPass, KernelBuildsGiveIdenticalBits) {
  for (const bool occlusion : {false, true}) {
    for (const LawMap law : {LawMap::own, LawMap::global}) {
      ASSERT_TRUE(select_footprint_kernel(FootprintKernel::baseline));
      const TeamTrace ref = trace_team(law, 1, occlusion);
      ASSERT_GT(ref.counts.size(), 0u);
      for (const FootprintKernel k : {FootprintKernel::avx2, FootprintKernel::avx512}) {
        if (!select_footprint_kernel(k)) {
          std::printf("kernel %d: not on this CPU, not compared\n", static_cast<int>(k));
          continue;
        }
        for (const int threads : {1, 2}) {
          const TeamTrace t = trace_team(law, threads, occlusion);
          SCOPED_TRACE(testing::Message() << "kernel " << static_cast<int>(k) << ", threads "
                                          << threads << ", global law " << (law == LawMap::global)
                                          << ", occlusion " << occlusion);
          EXPECT_EQ(t.counts, ref.counts);
          ASSERT_EQ(t.sums.size(), ref.sums.size());
          EXPECT_EQ(0, std::memcmp(t.sums.data(), ref.sums.data(), sizeof(double) * t.sums.size()));
          ASSERT_EQ(t.cells.size(), ref.cells.size());
          EXPECT_EQ(0,
                    std::memcmp(t.cells.data(), ref.cells.data(), sizeof(float) * t.cells.size()));
        }
      }
    }
  }
  // Occlusion hid some cells: fewer visited than without.
  ASSERT_TRUE(select_footprint_kernel(FootprintKernel::baseline));
  const TeamTrace blind = trace_team(LawMap::own, 1), occluded = trace_team(LawMap::own, 1, true);
  EXPECT_LT(occluded.counts[0] + occluded.counts[12], blind.counts[0] + blind.counts[12]);
  // Some groups were skipped as covered, so the skipping paths ran too.
  ASSERT_TRUE(select_footprint_kernel(FootprintKernel::baseline));
  const TeamTrace t = trace_team(LawMap::own, 1);
  std::int64_t visited = 0, evaluated = 0;
  // Per step: 4 counts for each of the 4 agents, then the global map's.
  for (std::size_t s = 0; s < 60; ++s) {
    for (std::size_t i = 0; i < 4; ++i) {
      visited += t.counts[s * 17 + i * 4];
      evaluated += t.counts[s * 17 + i * 4 + 1];
    }
  }
  EXPECT_LT(evaluated, visited * 9 / 10);
  EXPECT_GT(evaluated, 0);
  ASSERT_TRUE(select_footprint_kernel(FootprintKernel::best));
}

// Theorem 1: with no neighbours, the modified error (8) never decreases under law (11).
TEST(CoverageLaw, ModifiedErrorNeverDecreases) {
  const Grid g = make_grid(Domain{0, 0, 25, 25}, 0.05);
  const double s_star = 2.0 * sensing_supremum(kSensing);  // S* > N sup S with N = 1
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> up(3.0, 22.0), ut(-kPi, kPi);
  for (int trial = 0; trial < 4; ++trial) {
    CoverageTeam team(g, {Obstacle{{11, 15}, 1, 1}, Obstacle{{15, 5}, 1, 1}}, 1, kSensing,
                      kCoverage, LawMap::own);
    std::vector<Pose> q{{up(rng), up(rng), ut(rng)}};
    double prev = -std::numeric_limits<double>::infinity();
    double first = 0.0;
    for (int step = 0; step < 1000; ++step) {
      const double hp_before = team.own_map(0).hprime_integral();
      team.step(q, 0.01, 1);
      const FootprintSums& s = team.sums(0);
      const double e_hat = -(s_star * hp_before - s.hS);
      if (step == 0) first = e_hat;
      // Tolerance: the float quadrature's noise, far below the steady rise per step.
      ASSERT_GE(e_hat, prev - 1e-9 * std::abs(prev)) << "trial " << trial << " step " << step;
      prev = e_hat;
      q[0] = integrate_unicycle(q[0], coverage_command(kCoverage, s), 0.01);
    }
    EXPECT_GT(prev, first);
  }
}

TEST(CoverageLaw, PaperGainsGiveModestSpeeds) {
  // With k_u = 0.3 and k_omega = 1.0 on the paper's scene, |u| stays under ~0.5, |omega| under ~7.
  const Grid g = make_grid(Domain{0, 0, 25, 25}, 0.05);
  CoverageTeam team(g, {}, 1, kSensing, kCoverage, LawMap::own);
  std::vector<Pose> q{{4.0, 4.0, 0.8}};
  double umax = 0, wmax = 0;
  for (int step = 0; step < 3000; ++step) {
    team.step(q, 0.01, 1);
    const Command c = coverage_command(kCoverage, team.sums(0));
    umax = std::max(umax, std::abs(c.u));
    wmax = std::max(wmax, std::abs(c.omega));
    q[0] = integrate_unicycle(q[0], c, 0.01);
  }
  EXPECT_LT(umax, 0.6);
  EXPECT_LT(wmax, 7.0);
  EXPECT_GT(umax + wmax, 1e-3);  // it does move
}

}  // namespace
}  // namespace covsim
