#include "core/coverage_law.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/lanes.hpp"

namespace covsim {

namespace {

using lanes::splat;
using lanes::vb;
using lanes::vf;
using lanes::vi;
using lanes::vmax;
using lanes::vmin;
using lanes::vselect;
constexpr int kLanes = lanes::kWidth;

// atan(t) for t in [0, 1]: t P(t^2) with P of degree 7, a least-squares fit in relative
// error (|error| < 4e-8, below single precision). Estrin's scheme keeps the dependency chain
// short, which is what bounds this loop.
inline vf atan_unit(vf t) {
  const vf z = t * t;
  const vf z2 = z * z;
  const vf z4 = z2 * z2;
  const vf p01 = 0.9999993347899369f - 0.3332985361684279f * z;
  const vf p23 = 0.19946477179988623f - 0.1390819091076637f * z;
  const vf p45 = 0.09641109126103085f - 0.05589800054340731f * z;
  const vf p67 = 0.021853388923843513f - 0.004052014882595998f * z;
  const vf p03 = p01 + p23 * z2;
  const vf p47 = p45 + p67 * z2;
  return t * (p03 + p47 * z4);
}

struct RowConstants {
  float dx0, h, dy, c, s, R2, alpha, alpha2, c_star, dt, apex2;
};

struct Lanes {
  vf mu{}, nu{}, hs{}, inside{};
  lanes::CoverageDelta own;
  lanes::CoveredCount global;
};

// Eight cells starting at dx: law integrands against ql, the own map qo updated in place,
// S dt into dq. Lanes with in_d false (outside D, or past the row's end) change nothing.
__attribute__((always_inline)) inline void cells8(const RowConstants& k, vf dx, vi in_d, vf ql,
                                                  vf& qo, vf& dq, Lanes& acc) {
  const vf bx = dx * k.c + k.dy * k.s;   // body frame: along the heading
  const vf by = -dx * k.s + k.dy * k.c;  // body frame: to the left
  const vf rho2 = vmax(dx * dx + k.dy * k.dy, splat(1e-30f));
  const vf c1 = k.R2 - rho2;
  const vi sign = lanes::bits(by) & static_cast<int>(0x80000000u);
  const vf aby = lanes::from_bits(lanes::bits(by) ^ sign);  // |by|
  // Points behind (bx <= 0) get |phi| >= pi/2 > alpha, so the cone test below rejects them.
  const vf base = atan_unit(vmin(vmax(bx, splat(0.0f)), aby) / vmax(vmax(bx, aby), splat(1e-30f)));
  const vf mag = vselect(aby > bx, 1.5707963267948966f - base, base);
  const vf phi = lanes::from_bits(lanes::bits(mag) | sign);  // sign of by
  const vf g = k.alpha2 - phi * phi;                         // C2 C3 = alpha^2 - phi^2
  const vf inside = lanes::ones((c1 > 0.0f) & (g > 0.0f) & in_d);
  // One division for two reciprocals: 1/D and 1/rho^2 from 1/(D rho^2).
  const vf den = vmax(g + 2.0f * k.alpha * c1, splat(1e-30f));
  const vf r = 1.0f / (den * rho2);
  const vf inv_den = inside * rho2 * r;  // 0 outside the sector
  const vf inv_rho2 = den * r;
  const vf sv = c1 * g * inv_den;  // S = 1/(1/C1 + 1/C2 + 1/C3)
  const vf gd = g * inv_den;
  const vf a1 = gd * gd;  // S^2 / C1^2
  const vf cd = c1 * inv_den;
  const vf b = -4.0f * k.alpha * phi * cd * cd;         // S^2 (1/C3^2 - 1/C2^2)
  const vf ds_ds = 2.0f * a1 * bx + b * by * inv_rho2;  // dS/dx cos th + dS/dy sin th
  const vf wl = vmax(k.c_star - ql, splat(0.0f));
  const vf hp = inside * 3.0f * wl * wl;
  // The gradient has an integrable 1/rho singularity at the apex, which the midpoint rule
  // samples badly: a cell centre next to the apex would jolt u by several m/s.
  const vf hp_law = vselect(rho2 > k.apex2, hp, splat(0.0f));
  acc.mu += hp_law * ds_ds;
  acc.nu -= hp_law * b;  // dS/dtheta = -b
  acc.hs += hp * sv;
  acc.inside += inside;
  dq = sv * k.dt;
  acc.own.add(qo, dq, k.c_star);
}

// One row of n cells, eight at a time; the tail goes through zero-padded copies whose extra
// lanes have mask 0. A group whose cells of D all have Q_i >= C* is skipped: there h and h'
// vanish (no law integrand, no change of e_i, e^_i or E), so nothing observable depends on
// integrating Q_i further. Returns the number of cells evaluated.
__attribute__((target_clones("avx2", "default"))) int row_kernel(
    const RowConstants& k, int n, const float* ql, float* qo, float* qg, const std::uint8_t* mask,
    float* dq, bool law_is_own, Lanes& acc) {
  const vf step = {0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f};
  int evaluated = 0;
  // Returns whether the group was evaluated; o and d come back for the caller to store.
  // Always inlined: a call between this function's target clones would pass the 8-lane
  // vectors by value under two different ABIs (what -Wno-psabi silences).
  auto group = [&](int i, vf& o, const vf& l, vi in_d, vf& d) __attribute__((always_inline)) {
    if (!lanes::any(in_d & (o < k.c_star))) {
      d = vf{};
      return false;
    }
    const vf dx = k.dx0 + (static_cast<float>(i) + step) * k.h;
    cells8(k, dx, in_d, law_is_own ? o : l, o, d, acc);
    return true;
  };
  constexpr std::size_t kBytes = sizeof(vf);
  int i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    vf o, l{}, d;
    std::memcpy(&o, qo + i, kBytes);
    if (!law_is_own) std::memcpy(&l, ql + i, kBytes);
    if (group(i, o, l, lanes::mask_lanes(mask + i), d)) {
      std::memcpy(qo + i, &o, kBytes);
      if (qg != nullptr) {
        vf gv;
        std::memcpy(&gv, qg + i, kBytes);
        acc.global.add(gv, d, k.c_star);
        std::memcpy(qg + i, &gv, kBytes);
      }
      evaluated += kLanes;
    }
    std::memcpy(dq + i, &d, kBytes);
  }
  if (i < n) {
    const std::size_t m = static_cast<std::size_t>(n - i);
    vf o{}, l{}, d;
    std::uint8_t mb[kLanes] = {};
    std::memcpy(&o, qo + i, sizeof(float) * m);
    if (!law_is_own) std::memcpy(&l, ql + i, sizeof(float) * m);
    std::memcpy(mb, mask + i, m);
    if (group(i, o, l, lanes::mask_lanes(mb), d)) {
      std::memcpy(qo + i, &o, sizeof(float) * m);
      if (qg != nullptr) {
        vf gv{};
        std::memcpy(&gv, qg + i, sizeof(float) * m);
        acc.global.add(gv, d, k.c_star);
        std::memcpy(qg + i, &gv, sizeof(float) * m);
      }
      evaluated += static_cast<int>(m);
    }
    std::memcpy(dq + i, &d, sizeof(float) * m);
  }
  return evaluated;
}

}  // namespace

void plan_footprint(const SensingParams& sp, const Pose& q, const Grid& g, FootprintPatch& patch) {
  patch.clear();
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
    patch.iy.push_back(iy);
    patch.ix0.push_back(ix0);
    patch.count.push_back(ix1 - ix0 + 1);
    patch.offset.push_back(used);
    used += ix1 - ix0 + 1;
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
    out.law.cells_evaluated +=
        row_kernel(k, n, ql, qo, global_q ? global_q + base : nullptr, mask + base,
                   patch.dq.data() + patch.offset[r], law_is_own, acc);
    out.law.cells_visited += n;
  }
  const double area = g.cell_area();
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
                             FootprintPatch& patch) {
  plan_footprint(sp, q, own.grid(), patch);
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
