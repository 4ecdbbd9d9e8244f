#include "core/unicycle.hpp"

#include <cmath>

namespace covsim {

Pose integrate_unicycle(const Pose& q, const Command& c, double dt) {
  Pose out = q;
  const double dth = c.omega * dt;
  if (std::abs(dth) < 1e-9) {
    // Straight line; the arc formula loses precision as omega -> 0.
    const double mid = q.theta + 0.5 * dth;
    out.x += c.u * dt * std::cos(mid);
    out.y += c.u * dt * std::sin(mid);
  } else {
    const double r = c.u / c.omega;
    out.x += r * (std::sin(q.theta + dth) - std::sin(q.theta));
    out.y += r * (std::cos(q.theta) - std::cos(q.theta + dth));
  }
  out.theta = wrap_angle(q.theta + dth);
  return out;
}

}  // namespace covsim
