#include "covsim/core/unicycle.hpp"

#include <algorithm>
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

Command go_to(const Pose& q, const Eigen::Vector2d& target, double speed, double heading_gain) {
  const Eigen::Vector2d to = target - q.position();
  const double err = wrap_angle(std::atan2(to.y(), to.x()) - q.theta);
  return {std::min(speed, to.norm()) * std::max(0.0, std::cos(err)), heading_gain * err};
}

}  // namespace covsim
