#include "covsim/core/sector.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace covsim {

std::vector<Eigen::Vector2d> sector_outline(const SensingParams& sp, const Pose& q,
                                            int arc_segments) {
  if (arc_segments < 1) {
    throw std::invalid_argument("sector_outline: " + std::to_string(arc_segments) +
                                " arc segments, need >= 1");
  }
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<std::size_t>(arc_segments) + 2);
  out.emplace_back(q.x, q.y);
  for (int k = 0; k <= arc_segments; ++k) {
    const double a = q.theta - sp.alpha + 2.0 * sp.alpha * k / arc_segments;
    out.emplace_back(q.x + sp.R * std::cos(a), q.y + sp.R * std::sin(a));
  }
  return out;
}

std::vector<double> rear_fan_bearings(double alpha, int rays) {
  if (rays < 2)
    throw std::invalid_argument("rear_fan_bearings: " + std::to_string(rays) + " rays, need >= 2");
  std::vector<double> out(static_cast<std::size_t>(rays));
  for (int k = 0; k < rays; ++k)
    out[static_cast<std::size_t>(k)] = kPi - alpha + 2.0 * alpha * k / (rays - 1);
  return out;
}

}  // namespace covsim
