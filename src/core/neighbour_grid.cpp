#include "covsim/core/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>

namespace covsim {

namespace {
// Through uint64: shifting a negative cell index left is undefined behaviour.
std::int64_t pack(std::int64_t cx, std::int64_t cy) {
  return static_cast<std::int64_t>((static_cast<std::uint64_t>(cx) << 32) ^
                                   (static_cast<std::uint64_t>(cy) & 0xffffffffULL));
}
}  // namespace

std::int64_t NeighbourGrid::key(const Eigen::Vector2d& p) const {
  return pack(static_cast<std::int64_t>(std::floor(p.x() / cell_)),
              static_cast<std::int64_t>(std::floor(p.y() / cell_)));
}

void NeighbourGrid::build(const std::vector<Eigen::Vector2d>& points) {
  points_ = &points;
  for (auto& [k, v] : cells_) v.clear();
  for (std::size_t i = 0; i < points.size(); ++i) cells_[key(points[i])].push_back(i);
}

void NeighbourGrid::neighbours(std::size_t i, std::vector<std::size_t>& out) const {
  out.clear();
  const Eigen::Vector2d& p = (*points_)[i];
  const auto cx = static_cast<std::int64_t>(std::floor(p.x() / cell_));
  const auto cy = static_cast<std::int64_t>(std::floor(p.y() / cell_));
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const auto it = cells_.find(pack(cx + dx, cy + dy));
      if (it == cells_.end()) continue;
      for (std::size_t j : it->second) {
        if (j != i && ((*points_)[j] - p).norm() <= cell_) out.push_back(j);
      }
    }
  }
  // Sorted, so that neighbour order and hence every tie-break is deterministic.
  std::sort(out.begin(), out.end());
}

}  // namespace covsim
