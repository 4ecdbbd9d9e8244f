// A uniform grid over discs (robots, obstacles), for the queries of a step that must cost what
// they find rather than the number of discs: a robot's nearby obstacles, a ray's candidate
// targets, the contacts of a kinematic world.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "covsim/core/geometry.hpp"

namespace covsim {

class DiscGrid {
 public:
  /// `cell` (m): the grid's pitch; queries of about this reach visit 4 to 9 cells.
  explicit DiscGrid(double cell);

  /// Discs j with centre centres[j] and radius radii[j] (or `radius` for all when radii is
  /// empty). Rebuilding costs O(discs + cells); the grid spans the discs' bounding box, with
  /// its pitch widened where a far outlier would make it hold more cells than discs.
  void build(const std::vector<Eigen::Vector2d>& centres, const std::vector<double>& radii,
             double radius = 0.0);
  /// The obstacles as discs, in their order.
  void build(const std::vector<Obstacle>& obstacles);

  /// Every disc j whose surface lies within `reach` of p (|c_j - p| - r_j <= reach), in
  /// increasing order of j; a superset filtered by the exact test.
  void near(const Eigen::Vector2d& p, double reach, std::vector<std::size_t>& out) const;
  /// Every disc that may meet the segment from a to b widened by `reach`, in increasing order
  /// of j (candidates: callers test them exactly).
  void along(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double reach,
             std::vector<std::size_t>& out) const;

  /// min_j |c_j - p| - r_j over every disc (+inf with none): rings of doubling reach, so it
  /// costs what the nearest disc's distance does, not the number of discs.
  double nearest_surface(const Eigen::Vector2d& p) const;

  std::size_t size() const { return centres_.size(); }

 private:
  mutable std::vector<std::size_t> scratch_;
  void gather(double x0, double y0, double x1, double y1, std::vector<std::size_t>& out) const;

  double cell_;
  double pitch_ = 1.0;
  double x0_ = 0.0, y0_ = 0.0;
  int nx_ = 0, ny_ = 0;
  double max_radius_ = 0.0;
  std::vector<Eigen::Vector2d> centres_;
  std::vector<double> radii_;
  std::vector<std::uint32_t> start_;  // CSR: discs of cell k are items_[start_[k], start_[k+1])
  std::vector<std::uint32_t> items_;
};

}  // namespace covsim
