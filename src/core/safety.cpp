#include "core/safety.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace covsim {

SafetyResult safety_filter(const SafetyParams& sp, const Pose& q, const Command& nominal,
                           const std::vector<Neighbour>& neighbours) {
  const Eigen::Vector2d e(std::cos(q.theta), std::sin(q.theta));
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (const Neighbour& n : neighbours) {
    const Eigen::Vector2d p_ij = q.position() - n.position;
    const double rs = sp.r + n.radius + sp.margin;
    const double h = p_ij.squaredNorm() - rs * rs;
    // A pair of agents shares the barrier; an obstacle leaves all of it to the agent.
    const double share = n.is_obstacle ? 1.0 : 0.5;
    const double a = 2.0 * p_ij.dot(e);  // dh/dt per unit of u
    const double b = -sp.gamma * share * h;
    if (a > 0.0) {
      lo = std::max(lo, b / a);
    } else if (a < 0.0) {
      hi = std::min(hi, b / a);
    }
  }
  SafetyResult out{nominal, false};
  // Inside the barrier from both sides (only after a violation): hold still.
  const double u = lo > hi ? 0.0 : std::clamp(nominal.u, lo, hi);
  if (u != nominal.u) {
    out.cmd.u = u;
    out.modified = true;
  }
  return out;
}

}  // namespace covsim
