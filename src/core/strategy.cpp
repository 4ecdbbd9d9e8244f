#include "core/strategy.hpp"

#include <cmath>
#include <limits>

namespace covsim {

bool in_view(const AvoidanceParams& ap, const Pose& q, const Neighbour& n) {
  const PairRadii pr = pair_radii(ap, n.radius);
  const double d = (n.position - q.position()).norm();
  return d < pr.R_d && std::abs(bearing(q, n.position)) < ap.alpha;
}

bool rear_blocked(const std::vector<RearReading>& rear, double stop_distance) {
  for (const RearReading& r : rear) {
    if (r.range && *r.range < stop_distance) return true;
  }
  return false;
}

StrategyResult switching_strategy(const AvoidanceParams& ap, const Pose& q, const Command& nominal,
                                  const std::vector<Neighbour>& neighbours,
                                  const std::vector<RearReading>& rear, double turn_rate) {
  StrategyResult out{nominal, StrategyCase::coverage, -1};
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < neighbours.size(); ++j) {
    if (!in_view(ap, q, neighbours[j])) continue;
    const double gap =
        (neighbours[j].position - q.position()).norm() - pair_radii(ap, neighbours[j].radius).r;
    if (gap < best) {
      best = gap;
      out.neighbour = static_cast<int>(j);
    }
  }
  if (out.neighbour < 0) return out;

  const Neighbour& n = neighbours[static_cast<std::size_t>(out.neighbour)];
  const double phi = bearing(q, n.position);
  const double sigma = avoidance_sigma(ap.alpha, ap.beta, phi);
  if (sigma >= 1.0) return out;  // on the cone's edge: not in view for (26)

  const double u_av = -ap.k_i;
  if (rear_blocked(rear, ap.R_d)) {
    // Backing away would drive into what the rear fan sees: hold position and turn so that
    // |phi| grows and the neighbour leaves the cone.
    out.which = StrategyCase::rear_blocked;
    out.cmd = {0.0, phi >= 0.0 ? -turn_rate : turn_rate};
    return out;
  }
  const Eigen::Vector2d e(std::cos(q.theta), std::sin(q.theta));
  const Eigen::Vector2d p_ij = q.position() - n.position;
  const Eigen::Vector2d v_ij = u_av * e - n.velocity;
  const double d2 = p_ij.squaredNorm();
  // (27b): the rate of the bearing to j, so that phi_ij stays constant while backing away.
  const double omega_av = -(p_ij.y() * v_ij.x() - p_ij.x() * v_ij.y()) / d2;
  if (sigma > 0.0) {
    out.which = StrategyCase::avoid;
    out.cmd = {u_av, omega_av};
  } else {
    out.which = StrategyCase::avoid_ahead;
    out.cmd = {u_av, nominal.omega};
  }
  return out;
}

}  // namespace covsim
