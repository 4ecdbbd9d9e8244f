#include "covsim/core/uncovered_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace covsim {

void UncoveredSearch::begin(const CoverageMap& global) {
  const Grid& g = global.grid();
  const int bnx = (g.nx + kBlock - 1) / kBlock, bny = (g.ny + kBlock - 1) / kBlock;
  if (map_ != &global || bnx != bnx_ || bny != bny_) {
    map_ = &global;
    bnx_ = bnx;
    bny_ = bny;
    block_done_.assign(static_cast<std::size_t>(bnx) * static_cast<std::size_t>(bny), 0);
    state_.assign(global.values().size(), 0);
    touched_.clear();
  }
  for (std::size_t k : touched_) state_[k] = 0;
  touched_.clear();
}

bool UncoveredSearch::uncovered(std::size_t k) const {
  return map_->mask()[k] && map_->values()[k] < static_cast<float>(map_->c_star());
}

bool UncoveredSearch::candidate(std::size_t k, bool whole_region) {
  if (state_[k] == 0 && !uncovered(k)) {
    state_[k] = 2;
    touched_.push_back(k);
  }
  if (state_[k] != 0) return state_[k] == 1;
  // Flood the region from k: to min_cells when one cell is asked about (the answer is then
  // known), or whole when every candidate is wanted (each region is flooded once).
  const Grid& g = map_->grid();
  // Cells of this flood are marked 3 until it is decided.
  region_.clear();
  stack_.assign(1, k);
  state_[k] = 3;
  touched_.push_back(k);
  bool big = false;
  while (!stack_.empty()) {
    const std::size_t c = stack_.back();
    stack_.pop_back();
    region_.push_back(c);
    if (!whole_region && region_.size() >= min_cells_) {
      big = true;
      break;
    }
    const int ix = static_cast<int>(c % static_cast<std::size_t>(g.nx));
    const int iy = static_cast<int>(c / static_cast<std::size_t>(g.nx));
    const int nb[4][2] = {{ix - 1, iy}, {ix + 1, iy}, {ix, iy - 1}, {ix, iy + 1}};
    for (const auto& [jx, jy] : nb) {
      if (jx < 0 || jy < 0 || jx >= g.nx || jy >= g.ny) continue;
      const std::size_t j = g.index(jx, jy);
      if (state_[j] == 1) big = true;  // joins a region already known to be large
      if (state_[j] != 0 || !uncovered(j)) continue;
      state_[j] = 3;
      touched_.push_back(j);
      stack_.push_back(j);
    }
  }
  big = big || region_.size() >= min_cells_;
  // A stopped flood leaves cells on the stack marked 3: they are in the large region too.
  for (std::size_t c : stack_) state_[c] = big ? 1 : 0;
  for (std::size_t c : region_) state_[c] = big ? 1 : 2;
  return big;
}

void UncoveredSearch::scan_block(int bx, int by, std::vector<std::size_t>& out) {
  const std::size_t b =
      static_cast<std::size_t>(by) * static_cast<std::size_t>(bnx_) + static_cast<std::size_t>(bx);
  if (block_done_[b]) return;
  const Grid& g = map_->grid();
  const float c = static_cast<float>(map_->c_star());
  const float* q = map_->values().data();
  const std::uint8_t* m = map_->mask().data();
  const int x1 = std::min(g.nx, (bx + 1) * kBlock), y1 = std::min(g.ny, (by + 1) * kBlock);
  bool any = false;
  for (int iy = by * kBlock; iy < y1; ++iy) {
    const std::size_t row = g.index(0, iy);
    for (int ix = bx * kBlock; ix < x1; ++ix) {
      const std::size_t k = row + static_cast<std::size_t>(ix);
      if (m[k] && q[k] < c) {
        any = true;
        out.push_back(k);
      }
    }
  }
  if (!any) block_done_[b] = 1;
}

std::optional<std::size_t> UncoveredSearch::nearest(
    const Eigen::Vector2d& from, const std::function<bool(std::size_t)>& accept) {
  const Grid& g = map_->grid();
  const double side = kBlock * g.h;
  // Clamped as doubles: a far (or non-finite) position must not overflow the cast.
  auto block_of = [&](double v, double origin, int n) {
    const double b = std::floor((v - origin) / side);
    return static_cast<int>(std::clamp(std::isnan(b) ? 0.0 : b, 0.0, double(n - 1)));
  };
  const int fx = block_of(from.x(), g.xmin, bnx_);
  const int fy = block_of(from.y(), g.ymin, bny_);
  const int rings = std::max({fx, bnx_ - 1 - fx, fy, bny_ - 1 - fy});
  std::vector<std::pair<double, std::size_t>> pending;
  std::vector<std::size_t> cells;
  auto dist2 = [&](std::size_t k) {
    const int ix = static_cast<int>(k % static_cast<std::size_t>(g.nx));
    const int iy = static_cast<int>(k / static_cast<std::size_t>(g.nx));
    return (Eigen::Vector2d(g.centre_x(ix), g.centre_y(iy)) - from).squaredNorm();
  };
  for (int ring = 0; ring <= rings; ++ring) {
    cells.clear();
    for (int by = fy - ring; by <= fy + ring; ++by) {
      if (by < 0 || by >= bny_) continue;
      const bool edge_row = by == fy - ring || by == fy + ring;
      for (int bx = fx - ring; bx <= fx + ring; bx += edge_row ? 1 : 2 * ring) {
        if (bx >= 0 && bx < bnx_) scan_block(bx, by, cells);
        if (ring == 0) break;
      }
    }
    for (std::size_t k : cells) pending.emplace_back(dist2(k), k);
    std::sort(pending.begin(), pending.end());
    // Cells of blocks beyond this ring lie more than ring block sides from `from` (by half
    // a cell at least), so every pending cell nearer than that comes before all of them.
    const double bound =
        ring == rings ? std::numeric_limits<double>::infinity() : (ring * side) * (ring * side);
    std::size_t used = 0;
    for (; used < pending.size() && pending[used].first <= bound; ++used) {
      const std::size_t k = pending[used].second;
      if (candidate(k, false) && accept(k)) return k;
    }
    pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(used));
  }
  return std::nullopt;
}

void UncoveredSearch::all(std::vector<std::size_t>& out) {
  out.clear();
  std::vector<std::size_t> cells;
  for (int by = 0; by < bny_; ++by)
    for (int bx = 0; bx < bnx_; ++bx) scan_block(bx, by, cells);
  std::sort(cells.begin(), cells.end());
  for (std::size_t k : cells) {
    if (candidate(k, true)) out.push_back(k);
  }
}

}  // namespace covsim
