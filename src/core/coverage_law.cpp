// No contraction into FMA: the AVX-512 build has FMA, the others do not, and a fused
// multiply-add rounds once where they round twice. Before every include, so that every function
// of this file (those inlined into the kernels too) is compiled alike.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#else
#pragma GCC optimize("fp-contract=off")
#endif

#include "covsim/core/coverage_law.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "covsim/core/lanes.hpp"

namespace covsim {

namespace {

using lanes::vf;

struct RowConstants {
  float dx0, h, dy, c, s, R2, alpha, alpha2, c_star, dt, apex2;
};

struct Lanes {
  vf mu{}, nu{}, hs{}, inside{};
  lanes::CoverageDelta own;
  lanes::CoveredCount global;
};

// The row loop twice: for the eight-lane builds, and compiled as AVX-512 code.
namespace narrow {
#include "covsim/core/coverage_law.inc"
}  // namespace narrow
#if !defined(__clang__)
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
#endif
namespace wide {
#include "covsim/core/coverage_law.inc"
}  // namespace wide
#if !defined(__clang__)
#pragma GCC pop_options
#endif

// The builds of the row loop (the whole loop inlined into each, so that it is compiled for
// that target; a call between them would pass the vectors by value under two different ABIs,
// what -Wno-psabi silences). Plain functions rather than target_clones, so that a test can
// run each and compare their bits.
using RowKernel = int (*)(const RowConstants&, int, const float*, float*, float*,
                          const std::uint8_t*, float*, bool, Lanes&);

__attribute__((target("arch=x86-64-v4"))) int row_kernel_avx512(const RowConstants& k, int n,
                                                                const float* ql, float* qo,
                                                                float* qg, const std::uint8_t* mask,
                                                                float* dq, bool law_is_own,
                                                                Lanes& acc) {
  return wide::row_kernel_lanes<true>(k, n, ql, qo, qg, mask, dq, law_is_own, acc);
}

__attribute__((target("avx2"))) int row_kernel_avx2(const RowConstants& k, int n, const float* ql,
                                                    float* qo, float* qg, const std::uint8_t* mask,
                                                    float* dq, bool law_is_own, Lanes& acc) {
  return narrow::row_kernel_lanes<false>(k, n, ql, qo, qg, mask, dq, law_is_own, acc);
}

int row_kernel_baseline(const RowConstants& k, int n, const float* ql, float* qo, float* qg,
                        const std::uint8_t* mask, float* dq, bool law_is_own, Lanes& acc) {
  return narrow::row_kernel_lanes<false>(k, n, ql, qo, qg, mask, dq, law_is_own, acc);
}

bool cpu_has(FootprintKernel k) {
  __builtin_cpu_init();
  switch (k) {
    case FootprintKernel::avx512:
      // x86-64-v4's features by name: clang knows no level names here.
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl");
    case FootprintKernel::avx2:
      return __builtin_cpu_supports("avx2");
    case FootprintKernel::baseline:
    case FootprintKernel::best:
      return true;
  }
  return false;
}

RowKernel kernel_of(FootprintKernel k) {
  switch (k) {
    case FootprintKernel::avx512:
      return row_kernel_avx512;
    case FootprintKernel::avx2:
      return row_kernel_avx2;
    case FootprintKernel::baseline:
      return row_kernel_baseline;
    case FootprintKernel::best:
      break;
  }
  if (cpu_has(FootprintKernel::avx512)) return row_kernel_avx512;
  if (cpu_has(FootprintKernel::avx2)) return row_kernel_avx2;
  return row_kernel_baseline;
}

std::atomic<RowKernel>& row_kernel() {
  static std::atomic<RowKernel> k{kernel_of(FootprintKernel::best)};
  return k;
}

// The disk's per-cell loop (the isotropic baseline), scalar and in double, filling what the
// sector's kernels fill. It skips the cells whose Q_i reached C*, one by one where the kernels
// skip groups of eight, for the same reason: there h' of Q_i (and of Q >= Q_i) vanishes and Q
// is covered already, so only Q's values beyond C* would change.
struct DiskRow {
  double dx0, dy, h, inv_r02, peak, c, s, dt;  ///< inv_r02 = 1 / rho0^2
  float c_star;
};

struct DiskSums {
  double mu = 0.0, nu = 0.0, hs = 0.0, dh = 0.0, dhp = 0.0;
  std::int64_t inside = 0, covered = 0, global_covered = 0;
};

int disk_row(const DiskRow& k, int n, const float* ql, float* qo, float* qg,
             const std::uint8_t* mask, float* dq, bool law_is_own, DiskSums& acc) {
  const double cs = k.c_star;
  int evaluated = 0;
  for (int i = 0; i < n; ++i) {
    if (mask[i] == 0 || !(qo[i] < k.c_star)) {
      dq[i] = 0.0f;
      continue;
    }
    ++evaluated;
    const double dx = k.dx0 + i * k.h;
    const double w = 1.0 - (dx * dx + k.dy * k.dy) * k.inv_r02;
    if (!(w > 0.0)) {
      dq[i] = 0.0f;
      continue;
    }
    const double S = k.peak * w * w;
    const double grad = 4.0 * k.peak * w * k.inv_r02;  // dS/d(x, y) = grad (dx, dy)
    const double gx = grad * dx, gy = grad * k.dy;
    const double wl = std::max(cs - static_cast<double>(law_is_own ? qo[i] : ql[i]), 0.0);
    const double hp = 3.0 * wl * wl;
    acc.mu += hp * (gx * k.c + gy * k.s);
    acc.nu += hp * (-gx * k.s + gy * k.c);
    acc.hs += hp * S;
    ++acc.inside;
    const float d = static_cast<float>(S * k.dt);
    dq[i] = d;
    // h(C* - Q_i) = max(0, C* - Q_i)^3 and its derivative before and after, as the map sums them.
    const double w0 = std::max(cs - static_cast<double>(qo[i]), 0.0);
    qo[i] += d;
    const double w1 = std::max(cs - static_cast<double>(qo[i]), 0.0);
    acc.dh += w1 * w1 * w1 - w0 * w0 * w0;
    acc.dhp += 3.0 * (w1 * w1 - w0 * w0);
    acc.covered += (w0 > 0.0 && w1 <= 0.0) ? 1 : 0;
    if (qg != nullptr) {
      const bool before = qg[i] < k.c_star;
      qg[i] += d;
      acc.global_covered += (before && qg[i] >= k.c_star) ? 1 : 0;
    }
  }
  return evaluated;
}

}  // namespace

void plan_footprint(const SensingParams& sp, const Pose& q, const Grid& g, FootprintPatch& patch,
                    const Viewpoint* view) {
  patch.clear();
  const bool occluded = view != nullptr && !view->discs.empty();
  thread_local std::vector<std::pair<int, int>> runs;
  const Bounds b = sector_bounds(sp, q);
  // Rows whose centre lies within the sector's y-extent; a cell is inside only if its centre is.
  const int iy0 = std::max(0, static_cast<int>(std::floor((b.ymin - g.ymin) / g.h - 0.5)));
  const int iy1 = std::min(g.ny - 1, static_cast<int>(std::ceil((b.ymax - g.ymin) / g.h - 0.5)));
  const SectorScan scan = sector_scan(sp, q);
  int used = 0;
  for (int iy = iy0; iy <= iy1; ++iy) {
    double x0 = 0.0, x1 = 0.0;
    if (!sector_row_span(scan, g.centre_y(iy), x0, x1)) continue;
    // One cell of slack each side: the kernel's own test decides, the span only bounds it.
    const int ix0 = std::max(0, static_cast<int>(std::ceil((x0 - g.xmin) / g.h - 0.5)) - 1);
    const int ix1 = std::min(g.nx - 1, static_cast<int>(std::floor((x1 - g.xmin) / g.h - 0.5)) + 1);
    if (ix1 < ix0) continue;
    if (occluded) {
      view->visible_runs(g, iy, ix0, ix1, runs);
    } else {
      runs.assign(1, {ix0, ix1 - ix0 + 1});
    }
    for (const auto& [start, count] : runs) {
      patch.iy.push_back(iy);
      patch.ix0.push_back(start);
      patch.count.push_back(count);
      patch.offset.push_back(used);
      used += count;
    }
  }
  // Grow only: the values are all written by the pass, so no need to clear them.
  if (patch.dq.size() < static_cast<std::size_t>(used))
    patch.dq.resize(static_cast<std::size_t>(used));
}

SliceSums evaluate_rows(const SensingParams& sp, const CoverageParams& cp, const Pose& q, double dt,
                        CoverageMap& own, const CoverageMap* law_map, CoverageMap* global,
                        FootprintPatch& patch, std::size_t r0, std::size_t r1) {
  const Grid& g = own.grid();
  float* global_q = global != nullptr ? global->q_.data() : nullptr;
  const bool law_is_own = law_map == nullptr || law_map == &own;
  // A tiled own map holds every row of the patch (allocate); a tiled law map other than the own
  // one may not, so its rows go through a copy.
  const bool own_tiled = own.layout_ == CoverageMap::Layout::tiled;
  const bool law_tiled = !law_is_own && law_map->layout_ == CoverageMap::Layout::tiled;
  const float* law_q = law_is_own || law_tiled ? nullptr : law_map->q_.data();
  float* own_q = own_tiled ? nullptr : own.q_.data();
  thread_local std::vector<float> law_row;
  const std::uint8_t* mask = own.mask_->data();
  RowConstants k{};
  k.h = static_cast<float>(g.h);
  k.c = static_cast<float>(std::cos(q.theta));
  k.s = static_cast<float>(std::sin(q.theta));
  k.R2 = static_cast<float>(sp.R * sp.R);
  k.alpha = static_cast<float>(sp.alpha);
  k.alpha2 = static_cast<float>(sp.alpha * sp.alpha);
  k.c_star = static_cast<float>(cp.c_star);
  k.dt = static_cast<float>(dt);
  k.apex2 = static_cast<float>(g.h * g.h);
  // Eight single-precision lanes over the slice (a thousand cells or two): their rounding is
  // far below the grid's quadrature error.
  Lanes acc;
  SliceSums out;
  const RowKernel row_kernel_now = row_kernel().load(std::memory_order_relaxed);
  const bool disk = sp.shape == FootprintShape::disk;
  DiskRow dk{};
  DiskSums dacc;
  if (disk) {
    const double rho0 = disk_radius(sp);
    dk.h = g.h;
    dk.inv_r02 = 1.0 / (rho0 * rho0);
    dk.peak = disk_peak(sp);
    dk.c = std::cos(q.theta);
    dk.s = std::sin(q.theta);
    dk.dt = dt;
    dk.c_star = k.c_star;
  }
  for (std::size_t r = r0; r < r1; ++r) {
    const int n = patch.count[r];
    const int ix0 = patch.ix0[r], iy = patch.iy[r];
    k.dx0 = static_cast<float>(g.centre_x(ix0) - q.x);
    k.dy = static_cast<float>(g.centre_y(iy) - q.y);
    const std::size_t base = g.index(ix0, iy);
    float* qo = own_tiled ? own.held(ix0, iy) : own_q + base;
    const float* ql = law_q != nullptr ? law_q + base : nullptr;
    if (law_tiled) {
      law_row.resize(static_cast<std::size_t>(n));
      law_map->read_row(iy, ix0, n, law_row.data());
      ql = law_row.data();
    }
    float* qg = global_q ? global_q + base : nullptr;
    float* dq = patch.dq.data() + patch.offset[r];
    if (disk) {
      dk.dx0 = g.centre_x(ix0) - q.x;
      dk.dy = g.centre_y(iy) - q.y;
      out.law.cells_evaluated += disk_row(dk, n, ql, qo, qg, mask + base, dq, law_is_own, dacc);
    } else {
      out.law.cells_evaluated += row_kernel_now(k, n, ql, qo, qg, mask + base, dq, law_is_own, acc);
    }
    out.law.cells_visited += n;
  }
  const double area = g.cell_area();
  if (disk) {
    out.law.a1 = dacc.mu * area;
    out.law.a2 = dacc.nu * area;
    out.law.hS = dacc.hs * area;
    out.law.cells_inside = dacc.inside;
    out.dh = dacc.dh;
    out.dhprime = dacc.dhp;
    out.newly_covered = dacc.covered;
    out.global_newly_covered = dacc.global_covered;
    return out;
  }
  out.law.a1 = lanes::sum(acc.mu) * area;
  out.law.a2 = lanes::sum(acc.nu) * area;
  out.law.hS = lanes::sum(acc.hs) * area;
  out.law.cells_inside = static_cast<std::int64_t>(lanes::sum(acc.inside));
  out.dh = lanes::sum(acc.own.dh);
  out.dhprime = lanes::sum(acc.own.dhp);
  out.newly_covered = static_cast<std::int64_t>(lanes::sum(acc.own.covered));
  out.global_newly_covered = static_cast<std::int64_t>(lanes::sum(acc.global.covered));
  return out;
}

bool select_footprint_kernel(FootprintKernel k) {
  if (!cpu_has(k)) return false;
  row_kernel().store(kernel_of(k), std::memory_order_relaxed);
  return true;
}

void add_slice(CoverageMap& own, const SliceSums& s, FootprintSums& total) {
  own.add_to_sums(s.dh, s.dhprime, s.newly_covered);
  total.a1 += s.law.a1;
  total.a2 += s.law.a2;
  total.hS += s.law.hS;
  total.cells_visited += s.law.cells_visited;
  total.cells_evaluated += s.law.cells_evaluated;
  total.cells_inside += s.law.cells_inside;
}

void add_to_global(CoverageMap& global, const SliceSums& s) {
  global.add_to_sums(0.0, 0.0, s.global_newly_covered);
}

FootprintSums footprint_pass(const SensingParams& sp, const CoverageParams& cp, const Pose& q,
                             double dt, CoverageMap& own, const CoverageMap* law_map,
                             FootprintPatch& patch, const Viewpoint* view) {
  plan_footprint(sp, q, own.grid(), patch, view);
  own.allocate(patch);
  FootprintSums total;
  add_slice(own, evaluate_rows(sp, cp, q, dt, own, law_map, nullptr, patch, 0, patch.iy.size()),
            total);
  return total;
}

std::int64_t uncovered_in_patch(const CoverageMap& m, const FootprintPatch& p, std::size_t r0,
                                std::size_t r1) {
  std::int64_t n = 0;
  const Grid& g = m.grid();
  const float c = static_cast<float>(m.c_star());
  // Plain pointers and a branch-free count: the loop vectorises (it visits every footprint
  // cell of every robot each step, as many cells as the pass itself).
  const float* q = m.values().data();
  for (std::size_t r = r0; r < r1; ++r) {
    const float* qr = q + g.index(p.ix0[r], p.iy[r]);
    const float* dq = p.dq.data() + p.offset[r];
    int row = 0;
    for (int k = 0; k < p.count[r]; ++k) row += (dq[k] > 0.0f) & (qr[k] < c);
    n += row;
  }
  return n;
}

}  // namespace covsim
