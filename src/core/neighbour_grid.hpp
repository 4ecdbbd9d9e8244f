// A uniform hash grid over planar points, for neighbour queries that cost O(N) per step
// rather than O(N^2).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace covsim {

class NeighbourGrid {
 public:
  /// `cell` (m) bounds the query radius: neighbours() finds every point within `cell`.
  explicit NeighbourGrid(double cell) : cell_(cell) {}

  void build(const std::vector<Eigen::Vector2d>& points);
  /// Indices j != i with |p_j - p_i| <= cell, in increasing order.
  void neighbours(std::size_t i, std::vector<std::size_t>& out) const;
  double cell() const { return cell_; }

 private:
  std::int64_t key(const Eigen::Vector2d& p) const;

  double cell_;
  const std::vector<Eigen::Vector2d>* points_ = nullptr;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

}  // namespace covsim
