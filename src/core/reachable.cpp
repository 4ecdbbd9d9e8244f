#include "covsim/core/reachable.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace covsim {

std::vector<std::uint8_t> reachable_cells(const Grid& g, const std::vector<std::uint8_t>& mask,
                                          const std::vector<Obstacle>& obstacles, double standoff,
                                          double reach) {
  const double x0 = g.xmin, y0 = g.ymin, x1 = g.xmin + g.nx * g.h, y1 = g.ymin + g.ny * g.h;
  auto inside_d = [&](const Eigen::Vector2d& p) {
    return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1;
  };
  auto rho = [&](std::size_t o) { return obstacles[o].radius + standoff; };
  // Only a cell inside some inflated disk (radius + standoff) lies outside the free set F of
  // robot positions; every other cell is reachable.
  std::vector<std::uint8_t> out = mask;
  std::vector<std::uint8_t> done(mask.size(), 0);
  const double step = 0.25 * g.h;
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    const Eigen::Vector2d c0 = obstacles[o].centre;
    // The obstacles whose inflated disks may hold a point within rho(o) + reach of o: they alone
    // bound F where a cell of o's disk can reach.
    std::vector<std::size_t> near;
    for (std::size_t j = 0; j < obstacles.size(); ++j)
      if ((obstacles[j].centre - c0).norm() < rho(o) + reach + rho(j)) near.push_back(j);
    auto blocked = [&](const Eigen::Vector2d& p) {
      for (std::size_t j : near)
        if ((p - obstacles[j].centre).norm() < rho(j)) return true;
      return false;
    };
    // F's boundary near o, sampled at h / 4, built only when a cell needs it.
    std::vector<Eigen::Vector2d> boundary;
    bool sampled = false;
    auto sample = [&] {
      sampled = true;
      auto keep = [&](const Eigen::Vector2d& p) {
        if (inside_d(p) && !blocked(p) && (p - c0).norm() < rho(o) + reach) boundary.push_back(p);
      };
      for (std::size_t j : near) {
        const int n = std::max(8, static_cast<int>(std::ceil(2.0 * kPi * rho(j) / step)));
        for (int k = 0; k < n; ++k) {
          const double a = 2.0 * kPi * k / n;
          // Just outside the circle, so that its own disk does not count it as blocked.
          const double r = rho(j) * (1.0 + 1e-12) + 1e-12;
          keep(obstacles[j].centre + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
        }
      }
      const double span = rho(o) + reach;
      const double bx0 = std::max(x0, c0.x() - span), bx1 = std::min(x1, c0.x() + span);
      const double by0 = std::max(y0, c0.y() - span), by1 = std::min(y1, c0.y() + span);
      for (double x = bx0; x <= bx1; x += step) {
        keep({x, y0});
        keep({x, y1});
      }
      for (double y = by0; y <= by1; y += step) {
        keep({x0, y});
        keep({x1, y});
      }
    };
    const int ix0 = std::max(0, static_cast<int>(std::floor((c0.x() - rho(o) - x0) / g.h)));
    const int ix1 = std::min(g.nx - 1, static_cast<int>(std::floor((c0.x() + rho(o) - x0) / g.h)));
    const int iy0 = std::max(0, static_cast<int>(std::floor((c0.y() - rho(o) - y0) / g.h)));
    const int iy1 = std::min(g.ny - 1, static_cast<int>(std::floor((c0.y() + rho(o) - y0) / g.h)));
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const std::size_t k = g.index(ix, iy);
        const Eigen::Vector2d c(g.centre_x(ix), g.centre_y(iy));
        const double from_centre = (c - c0).norm();
        if (!mask[k] || done[k] || from_centre >= rho(o)) continue;
        done[k] = 1;
        // F lies outside o's disk, so the radial projection onto its circle is nearest when it
        // is free, and bounds the distance from below when it is not.
        const double below = rho(o) - from_centre;
        if (below >= reach) {
          out[k] = 0;
          continue;
        }
        const Eigen::Vector2d radial =
            from_centre > 0.0 ? Eigen::Vector2d((c - c0) / from_centre) : Eigen::Vector2d(1, 0);
        const Eigen::Vector2d p = c0 + (rho(o) * (1.0 + 1e-12) + 1e-12) * radial;
        if (inside_d(p) && !blocked(p)) continue;
        if (!sampled) sample();
        double best = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector2d& b : boundary) best = std::min(best, (b - c).squaredNorm());
        out[k] = best < reach * reach ? 1 : 0;
      }
    }
  }
  return out;
}

}  // namespace covsim
