#include "core/reachable.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace covsim {

std::vector<std::uint8_t> reachable_cells(const Grid& g, const std::vector<std::uint8_t>& mask,
                                          const std::vector<Obstacle>& obstacles, double standoff,
                                          double reach) {
  const double x0 = g.xmin, y0 = g.ymin, x1 = g.xmin + g.nx * g.h, y1 = g.ymin + g.ny * g.h;
  auto blocked = [&](const Eigen::Vector2d& p) {
    for (const Obstacle& o : obstacles)
      if ((p - o.centre).norm() < o.radius + standoff) return true;
    return false;
  };
  // A cell outside the free set F is nearest to F's boundary: the free arcs of the inflated
  // circles and the free stretches of the rectangle's sides. Only boundary points within reach
  // of an inflated disk can matter.
  const double step = 0.25 * g.h;
  std::vector<Eigen::Vector2d> boundary;
  auto near_some_disk = [&](const Eigen::Vector2d& p) {
    for (const Obstacle& o : obstacles)
      if ((p - o.centre).norm() < o.radius + standoff + reach) return true;
    return false;
  };
  auto keep = [&](const Eigen::Vector2d& p) {
    const bool inside = p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1;
    if (inside && !blocked(p) && near_some_disk(p)) boundary.push_back(p);
  };
  for (const Obstacle& o : obstacles) {
    const double rho = o.radius + standoff;
    const int n = std::max(8, static_cast<int>(std::ceil(2.0 * kPi * rho / step)));
    // Just outside the circle, so that its own disk does not count it as blocked.
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * kPi * k / n;
      keep(o.centre + (rho * (1.0 + 1e-12) + 1e-12) * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  }
  const int nx = static_cast<int>(std::ceil((x1 - x0) / step));
  const int ny = static_cast<int>(std::ceil((y1 - y0) / step));
  for (int k = 0; k <= nx; ++k) {
    const double x = std::min(x1, x0 + k * step);
    keep({x, y0});
    keep({x, y1});
  }
  for (int k = 0; k <= ny; ++k) {
    const double y = std::min(y1, y0 + k * step);
    keep({x0, y});
    keep({x1, y});
  }

  std::vector<std::uint8_t> out(mask.size(), 0);
  const double reach2 = reach * reach;
  for (int iy = 0; iy < g.ny; ++iy) {
    for (int ix = 0; ix < g.nx; ++ix) {
      const std::size_t k = g.index(ix, iy);
      if (!mask[k]) continue;
      const Eigen::Vector2d c(g.centre_x(ix), g.centre_y(iy));
      if (!blocked(c)) {
        out[k] = 1;
        continue;
      }
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector2d& b : boundary) best = std::min(best, (b - c).squaredNorm());
      out[k] = best < reach2 ? 1 : 0;
    }
  }
  return out;
}

}  // namespace covsim
