#include "covsim/core/disc_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace covsim {

DiscGrid::DiscGrid(double cell) : cell_(cell) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw std::invalid_argument("DiscGrid: the cell must be positive and finite");
}

void DiscGrid::build(const std::vector<Obstacle>& obstacles) {
  std::vector<Eigen::Vector2d> centres;
  std::vector<double> radii;
  for (const Obstacle& o : obstacles) {
    centres.push_back(o.centre);
    radii.push_back(o.radius);
  }
  build(centres, radii);
}

void DiscGrid::build(const std::vector<Eigen::Vector2d>& centres, const std::vector<double>& radii,
                     double radius) {
  centres_ = centres;
  radii_ = radii.empty() ? std::vector<double>(centres.size(), radius) : radii;
  max_radius_ = 0.0;
  for (double r : radii_) max_radius_ = std::max(max_radius_, r);
  nx_ = ny_ = 0;
  start_.assign(1, 0);
  items_.clear();
  if (centres_.empty()) return;
  double x1 = centres_[0].x(), y1 = centres_[0].y();
  x0_ = x1;
  y0_ = y1;
  for (const Eigen::Vector2d& c : centres_) {
    x0_ = std::min(x0_, c.x());
    y0_ = std::min(y0_, c.y());
    x1 = std::max(x1, c.x());
    y1 = std::max(y1, c.y());
  }
  // Never more cells than a few per disc: one robot far outside D must not make the grid
  // the size of the distance to it.
  const double cells_wanted = 4.0 * static_cast<double>(centres_.size()) + 64.0;
  pitch_ = cell_;
  while (((x1 - x0_) / pitch_ + 1.0) * ((y1 - y0_) / pitch_ + 1.0) > cells_wanted) pitch_ *= 2.0;
  nx_ = static_cast<int>((x1 - x0_) / pitch_) + 1;
  ny_ = static_cast<int>((y1 - y0_) / pitch_) + 1;
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::uint32_t> cell_of(centres_.size());
  start_.assign(cells + 1, 0);
  for (std::size_t j = 0; j < centres_.size(); ++j) {
    const int ix = std::min(nx_ - 1, static_cast<int>((centres_[j].x() - x0_) / pitch_));
    const int iy = std::min(ny_ - 1, static_cast<int>((centres_[j].y() - y0_) / pitch_));
    cell_of[j] = static_cast<std::uint32_t>(iy * nx_ + ix);
    ++start_[cell_of[j] + 1];
  }
  for (std::size_t k = 0; k < cells; ++k) start_[k + 1] += start_[k];
  items_.resize(centres_.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t j = 0; j < centres_.size(); ++j)
    items_[fill[cell_of[j]]++] = static_cast<std::uint32_t>(j);  // increasing j within a cell
}

void DiscGrid::gather(double x0, double y0, double x1, double y1,
                      std::vector<std::size_t>& out) const {
  out.clear();
  if (nx_ == 0) return;
  // Discs are filed by centre: a box widened by the largest radius holds every centre that
  // a disc reaching the query box can have.
  x0 -= max_radius_;
  y0 -= max_radius_;
  x1 += max_radius_;
  y1 += max_radius_;
  // Clamped as doubles: a point 2^31 pitches away must not overflow the cast.
  const auto lo = [&](double v, double origin, int n) {
    const double c = std::floor((v - origin) / pitch_);
    return static_cast<int>(std::clamp(std::isnan(c) ? 0.0 : c, 0.0, double(n)));
  };
  const int ix0 = lo(x0, x0_, nx_), ix1 = lo(x1, x0_, nx_ - 1);
  const int iy0 = lo(y0, y0_, ny_), iy1 = lo(y1, y0_, ny_ - 1);
  if (x1 < x0_ || y1 < y0_) return;
  for (int iy = iy0; iy <= iy1 && iy < ny_; ++iy) {
    for (int ix = ix0; ix <= ix1 && ix < nx_; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) +
                            static_cast<std::size_t>(ix);
      for (std::uint32_t s = start_[k]; s < start_[k + 1]; ++s) out.push_back(items_[s]);
    }
  }
  std::sort(out.begin(), out.end());
}

void DiscGrid::near(const Eigen::Vector2d& p, double reach, std::vector<std::size_t>& out) const {
  gather(p.x() - reach, p.y() - reach, p.x() + reach, p.y() + reach, out);
  out.erase(
      std::remove_if(out.begin(), out.end(),
                     [&](std::size_t j) { return (centres_[j] - p).norm() - radii_[j] > reach; }),
      out.end());
}

void DiscGrid::along(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double reach,
                     std::vector<std::size_t>& out) const {
  gather(std::min(a.x(), b.x()) - reach, std::min(a.y(), b.y()) - reach,
         std::max(a.x(), b.x()) + reach, std::max(a.y(), b.y()) + reach, out);
}

double DiscGrid::nearest_surface(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  if (centres_.empty()) return best;
  // A disc whose surface lies within `reach` is among those near() finds, so the first
  // reach that finds one bounds the answer; the grid's whole span ends the doubling.
  const double span = (nx_ + ny_) * pitch_ + std::abs(p.x() - x0_) + std::abs(p.y() - y0_);
  for (double reach = cell_;; reach *= 2.0) {
    near(p, reach, scratch_);
    for (std::size_t j : scratch_) best = std::min(best, (centres_[j] - p).norm() - radii_[j]);
    if (best <= reach || reach > span) break;
  }
  if (!std::isfinite(best)) {
    for (std::size_t j = 0; j < centres_.size(); ++j)
      best = std::min(best, (centres_[j] - p).norm() - radii_[j]);
  }
  return best;
}

}  // namespace covsim
