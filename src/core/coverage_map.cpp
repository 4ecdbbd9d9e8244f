#include "core/coverage_map.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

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
                                std::to_string(d.height()) + " are not multiples of the grid resolution " +
                                std::to_string(h));
  }
  return g;
}

std::vector<std::uint8_t> domain_mask(const Grid& g, const std::vector<Obstacle>& obstacles) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(g.nx) * g.ny, 1);
  for (const Obstacle& o : obstacles) {
    const int ix0 = std::max(0, static_cast<int>(std::floor((o.centre.x() - o.radius - g.xmin) / g.h)));
    const int ix1 = std::min(g.nx - 1, static_cast<int>(std::ceil((o.centre.x() + o.radius - g.xmin) / g.h)));
    const int iy0 = std::max(0, static_cast<int>(std::floor((o.centre.y() - o.radius - g.ymin) / g.h)));
    const int iy1 = std::min(g.ny - 1, static_cast<int>(std::ceil((o.centre.y() + o.radius - g.ymin) / g.h)));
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

CoverageMap::CoverageMap(const Grid& g, std::shared_ptr<const std::vector<std::uint8_t>> mask, double c_star)
    : grid_(g), mask_(std::move(mask)), c_star_(c_star), c_star_f_(static_cast<float>(c_star)), q_(static_cast<std::size_t>(g.nx) * g.ny, 0.0f) {
  if (!mask_ || mask_->size() != q_.size()) throw std::invalid_argument("coverage map: mask size mismatch");
  recompute_sums();
}

void CoverageMap::recompute_sums() {
  sum_h_ = 0.0;
  sum_hprime_ = 0.0;
  uncovered_ = 0;
  domain_cells_ = 0;
  const std::vector<std::uint8_t>& m = *mask_;
  for (std::size_t k = 0; k < q_.size(); ++k) {
    if (!m[k]) continue;
    ++domain_cells_;
    const double w = c_star_f_ - static_cast<double>(q_[k]);
    sum_h_ += h_of(w);
    sum_hprime_ += hprime_of(w);
    if (w > 0.0) ++uncovered_;
  }
}

void CoverageMap::deposit(const FootprintPatch& p) {
  const std::vector<std::uint8_t>& m = *mask_;
  for (std::size_t r = 0; r < p.iy.size(); ++r) {
    const std::size_t base = grid_.index(p.ix0[r], p.iy[r]);
    const float* dq = p.dq.data() + p.offset[r];
    for (int k = 0; k < p.count[r]; ++k) {
      const float inc = dq[k];
      const std::size_t idx = base + static_cast<std::size_t>(k);
      if (inc == 0.0f || !m[idx]) continue;
      const double w0 = c_star_f_ - static_cast<double>(q_[idx]);
      q_[idx] += inc;
      if (w0 <= 0.0) continue;  // already covered: h and h' stay zero
      const double w1 = c_star_f_ - static_cast<double>(q_[idx]);
      sum_h_ += h_of(w1) - h_of(w0);
      sum_hprime_ += hprime_of(w1) - hprime_of(w0);
      if (w1 <= 0.0) --uncovered_;
    }
  }
}

}  // namespace covsim
