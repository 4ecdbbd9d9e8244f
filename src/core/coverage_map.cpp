#include "covsim/core/coverage_map.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "covsim/core/lanes.hpp"
#include "covsim/core/work_pool.hpp"

namespace covsim {

namespace {
inline double h_of(double w) { return w > 0.0 ? w * w * w : 0.0; }
inline double hprime_of(double w) { return w > 0.0 ? 3.0 * w * w : 0.0; }
}  // namespace

Grid make_grid(const Domain& d, double h) {
  if (!(h > 0.0)) throw std::invalid_argument("grid resolution must be > 0");
  Grid g;
  g.xmin = d.xmin;
  g.ymin = d.ymin;
  g.h = h;
  const double fx = d.width() / h;
  const double fy = d.height() / h;
  g.nx = static_cast<int>(std::lround(fx));
  g.ny = static_cast<int>(std::lround(fy));
  if (g.nx <= 0 || g.ny <= 0 || std::abs(fx - g.nx) > 1e-6 || std::abs(fy - g.ny) > 1e-6) {
    throw std::invalid_argument("domain sides " + std::to_string(d.width()) + " x " +
                                std::to_string(d.height()) +
                                " are not multiples of the grid resolution " + std::to_string(h));
  }
  return g;
}

namespace {

// The footprint passes touch a few hundred short rows of the global map per robot: with 4 kB
// pages each row costs a TLB miss. Transparent huge pages, asked for before the first touch,
// map it in 2 MB pages where the kernel allows (a hint: nothing changes where it will not).
// BM_Swarm at 1,000 robots, one run of each build taken in turn: 2.4x the cells a second.
void advise_huge_pages(void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (bytes < 2 * kHuge) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t lo = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t hi = (begin + bytes) & ~(kHuge - 1);
  if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}
}  // namespace

std::vector<std::uint8_t> domain_mask(const Grid& g, const std::vector<Obstacle>& obstacles) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(g.nx) * g.ny, 1);
  for (const Obstacle& o : obstacles) {
    const int ix0 =
        std::max(0, static_cast<int>(std::floor((o.centre.x() - o.radius - g.xmin) / g.h)));
    const int ix1 =
        std::min(g.nx - 1, static_cast<int>(std::ceil((o.centre.x() + o.radius - g.xmin) / g.h)));
    const int iy0 =
        std::max(0, static_cast<int>(std::floor((o.centre.y() - o.radius - g.ymin) / g.h)));
    const int iy1 =
        std::min(g.ny - 1, static_cast<int>(std::ceil((o.centre.y() + o.radius - g.ymin) / g.h)));
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const double dx = g.centre_x(ix) - o.centre.x();
        const double dy = g.centre_y(iy) - o.centre.y();
        if (dx * dx + dy * dy < o.radius * o.radius) m[g.index(ix, iy)] = 0;
      }
    }
  }
  return m;
}

CoverageMap::CoverageMap(const Grid& g, std::shared_ptr<const std::vector<std::uint8_t>> mask,
                         double c_star, Tracking tracking, Layout layout)
    : grid_(g),
      mask_(std::move(mask)),
      c_star_(c_star),
      tracking_(tracking),
      c_star_f_(static_cast<float>(c_star)),
      layout_(layout) {
  const std::size_t cells = static_cast<std::size_t>(g.nx) * g.ny;
  if (!mask_ || mask_->size() != cells)
    throw std::invalid_argument("coverage map: mask size mismatch");
  if (layout_ == Layout::dense) {
    q_.reserve(cells);
    advise_huge_pages(q_.data(), cells * sizeof(float));
    q_.assign(cells, 0.0f);
  } else {
    if (tracking_ != Tracking::errors)
      throw std::invalid_argument("coverage map: a tiled map must track errors");
    row_lo_.assign(static_cast<std::size_t>(g.ny), 0);
    rows_.resize(static_cast<std::size_t>(g.ny));
  }
  recompute_sums();
}

void CoverageMap::read_row(int iy, int ix0, int n, float* out) const {
  std::fill(out, out + n, 0.0f);
  const std::vector<float>& row = rows_[static_cast<std::size_t>(iy)];
  const int lo = row_lo_[static_cast<std::size_t>(iy)];
  const int a = std::max(ix0, lo), b = std::min(ix0 + n, lo + static_cast<int>(row.size()));
  if (a < b) std::copy(row.begin() + (a - lo), row.begin() + (b - lo), out + (a - ix0));
}

void CoverageMap::allocate(const FootprintPatch& p) {
  if (layout_ != Layout::tiled) return;
  for (std::size_t r = 0; r < p.iy.size(); ++r) {
    const auto iy = static_cast<std::size_t>(p.iy[r]);
    std::vector<float>& row = rows_[iy];
    const int lo = row_lo_[iy], hi = lo + static_cast<int>(row.size());
    const int a = p.ix0[r], b = p.ix0[r] + p.count[r];
    if (!row.empty() && a >= lo && b <= hi) continue;
    const int new_lo = (row.empty() ? a : std::min(a, lo)) / kBlock * kBlock;
    const int new_hi =
        std::min(grid_.nx, ((row.empty() ? b : std::max(b, hi)) + kBlock - 1) / kBlock * kBlock);
    std::vector<float> wider(static_cast<std::size_t>(new_hi - new_lo), 0.0f);
    std::copy(row.begin(), row.end(), wider.begin() + (lo - new_lo));
    allocated_cells_ += wider.size() - row.size();
    row.swap(wider);
    row_lo_[iy] = new_lo;
  }
}

const std::vector<float>& CoverageMap::values() const {
  if (layout_ == Layout::dense) return q_;
  dense_copy_ = to_dense();
  return dense_copy_;
}

std::vector<float> CoverageMap::to_dense() const {
  if (layout_ == Layout::dense) return q_;
  std::vector<float> q(static_cast<std::size_t>(grid_.nx) * grid_.ny);
  for (int iy = 0; iy < grid_.ny; ++iy) read_row(iy, 0, grid_.nx, q.data() + grid_.index(0, iy));
  return q;
}

// Row-major in both layouts, so that a tiled map starts from the very sums of a dense one.
void CoverageMap::recompute_sums() {
  sum_h_ = 0.0;
  sum_hprime_ = 0.0;
  uncovered_ = 0;
  domain_cells_ = 0;
  const std::vector<std::uint8_t>& m = *mask_;
  for (int iy = 0; iy < grid_.ny; ++iy) {
    for (int ix = 0; ix < grid_.nx; ++ix) {
      const std::size_t k = grid_.index(ix, iy);
      if (!m[k]) continue;
      ++domain_cells_;
      const double w = c_star_f_ - static_cast<double>(at(ix, iy));
      if (w > 0.0) ++uncovered_;
      if (tracking_ == Tracking::coverage_only) continue;
      sum_h_ += h_of(w);
      sum_hprime_ += hprime_of(w);
    }
  }
}

namespace {

// Q += dq over one row, eight cells at a time; cells outside D (mask 0) are left alone.
// Delta is lanes::CoverageDelta (all sums) or lanes::CoveredCount (the uncovered count only).
// Inlined into each target clone of deposit_rows, so that it is compiled for that target.
template <class Delta>
__attribute__((always_inline)) inline void deposit_row(float* q, const float* dq,
                                                       const std::uint8_t* mask, int n,
                                                       float c_star, Delta& acc) {
  using lanes::vf;
  int i = 0;
  for (; i + lanes::kWidth <= n; i += lanes::kWidth) {
    vf qv, d;
    std::memcpy(&d, dq + i, sizeof d);
    if (!lanes::any(d != 0.0f)) continue;  // covered groups the pass skipped
    std::memcpy(&qv, q + i, sizeof qv);
    acc.add(qv, lanes::vselect(lanes::mask_lanes(mask + i), d, lanes::splat(0.0f)), c_star);
    std::memcpy(q + i, &qv, sizeof qv);
  }
  if (i < n) {
    const std::size_t m = static_cast<std::size_t>(n - i);
    vf qv{}, d{};
    std::uint8_t mb[lanes::kWidth] = {};
    std::memcpy(&qv, q + i, sizeof(float) * m);
    std::memcpy(&d, dq + i, sizeof(float) * m);
    std::memcpy(mb, mask + i, m);
    acc.add(qv, lanes::vselect(lanes::mask_lanes(mb), d, lanes::splat(0.0f)), c_star);
    std::memcpy(q + i, &qv, sizeof(float) * m);
  }
}

}  // namespace

// The rows of p with iy in [iy0, iy1). Not templates: GCC makes target clones of plain
// functions only, and the lane code must be compiled for each target.
template <class Delta>
__attribute__((always_inline)) inline void deposit_band(const Grid& g, float* q,
                                                        const FootprintPatch& p,
                                                        const std::uint8_t* mask, float c_star,
                                                        int iy0, int iy1, Delta& acc) {
  for (std::size_t r = 0; r < p.iy.size(); ++r) {
    if (p.iy[r] < iy0 || p.iy[r] >= iy1) continue;
    const std::size_t base = g.index(p.ix0[r], p.iy[r]);
    deposit_row(q + base, p.dq.data() + p.offset[r], mask + base, p.count[r], c_star, acc);
  }
}

__attribute__((target_clones("avx2", "default"))) void deposit_rows(const Grid& g, float* q,
                                                                    const FootprintPatch& p,
                                                                    const std::uint8_t* mask,
                                                                    float c_star, int iy0, int iy1,
                                                                    lanes::CoverageDelta& acc) {
  deposit_band(g, q, p, mask, c_star, iy0, iy1, acc);
}

__attribute__((target_clones("avx2", "default"))) void deposit_rows(const Grid& g, float* q,
                                                                    const FootprintPatch& p,
                                                                    const std::uint8_t* mask,
                                                                    float c_star, int iy0, int iy1,
                                                                    lanes::CoveredCount& acc) {
  deposit_band(g, q, p, mask, c_star, iy0, iy1, acc);
}

__attribute__((target_clones("avx2", "default"))) void deposit_segment(float* q, const float* dq,
                                                                       const std::uint8_t* mask,
                                                                       int n, float c_star,
                                                                       lanes::CoverageDelta& acc) {
  deposit_row(q, dq, mask, n, c_star, acc);
}

constexpr int kDepositBands = 8;

void CoverageMap::deposit(const FootprintPatch& p) {
  const auto c = static_cast<float>(c_star_f_);
  if (layout_ == Layout::tiled) {
    allocate(p);
    lanes::CoverageDelta acc;
    for (std::size_t r = 0; r < p.iy.size(); ++r) {
      deposit_segment(held(p.ix0[r], p.iy[r]), p.dq.data() + p.offset[r],
                      mask_->data() + grid_.index(p.ix0[r], p.iy[r]), p.count[r], c, acc);
    }
    add_to_sums(lanes::sum(acc.dh), lanes::sum(acc.dhp),
                static_cast<std::int64_t>(lanes::sum(acc.covered)));
    return;
  }
  if (tracking_ == Tracking::coverage_only) {
    lanes::CoveredCount acc;
    deposit_rows(grid_, q_.data(), p, mask_->data(), c, 0, grid_.ny, acc);
    add_to_sums(0.0, 0.0, static_cast<std::int64_t>(lanes::sum(acc.covered)));
    return;
  }
  lanes::CoverageDelta acc;
  deposit_rows(grid_, q_.data(), p, mask_->data(), c, 0, grid_.ny, acc);
  add_to_sums(lanes::sum(acc.dh), lanes::sum(acc.dhp),
              static_cast<std::int64_t>(lanes::sum(acc.covered)));
}

void CoverageMap::deposit_all(const std::vector<FootprintPatch>& patches, WorkPool& pool) {
  if (tracking_ != Tracking::coverage_only) {
    for (const FootprintPatch& p : patches) deposit(p);
    return;
  }
  const auto c = static_cast<float>(c_star_f_);
  double covered[kDepositBands] = {};
  pool.run(kDepositBands, [&](int b) {
    lanes::CoveredCount acc;
    const int iy0 = b * grid_.ny / kDepositBands, iy1 = (b + 1) * grid_.ny / kDepositBands;
    for (const FootprintPatch& p : patches)
      deposit_rows(grid_, q_.data(), p, mask_->data(), c, iy0, iy1, acc);
    covered[b] = lanes::sum(acc.covered);
  });
  double total = 0.0;
  for (double v : covered) total += v;
  add_to_sums(0.0, 0.0, static_cast<std::int64_t>(total));
}

}  // namespace covsim
