#include "covsim/core/strategy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace covsim {

const char* to_string(StrategyCase c) {
  switch (c) {
    case StrategyCase::coverage:
      return "coverage";
    case StrategyCase::avoid:
      return "avoid";
    case StrategyCase::avoid_ahead:
      return "avoid_ahead";
    case StrategyCase::rear_blocked:
      return "rear_blocked";
  }
  return "unknown";
}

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

double obstacle_speed_bound(const AvoidanceParams& ap, const Pose& q, double u,
                            const std::vector<Neighbour>& neighbours, bool& bound) {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (const Neighbour& n : neighbours) {
    if (!n.is_obstacle) continue;
    const double gap = (n.position - q.position()).norm() - n.radius;
    if (gap >= ap.R_d) continue;
    const double c = std::cos(bearing(q, n.position));  // speed towards it per unit of u
    const double cap = ap.obstacle_gain * (gap - ap.r);
    if (c > 1e-12) hi = std::min(hi, cap / c);
    if (c < -1e-12) lo = std::max(lo, cap / c);
  }
  const double out = lo > hi ? 0.0 : std::clamp(u, lo, hi);
  bound = out != u;
  return out;
}

namespace {

// (26)-(27) and the rear rule, before the obstacles' surface rule.
StrategyResult decide(const AvoidanceParams& ap, const Pose& q, const Command& nominal,
                      const std::vector<Neighbour>& neighbours,
                      const std::vector<RearReading>& rear, double turn_rate, int committed_turn) {
  StrategyResult out{nominal, StrategyCase::coverage, -1};
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < neighbours.size(); ++j) {
    if (neighbours[j].is_obstacle && !ap.obstacles_as_neighbours) continue;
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
    // |phi| grows and the neighbour leaves the cone, the same way as last step if blocked.
    out.which = StrategyCase::rear_blocked;
    out.turn = committed_turn != 0 ? committed_turn : (phi >= 0.0 ? -1 : 1);
    out.cmd = {0.0, out.turn * turn_rate};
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

}  // namespace

StrategyResult switching_strategy(const AvoidanceParams& ap, const Pose& q, const Command& nominal,
                                  const std::vector<Neighbour>& neighbours,
                                  const std::vector<RearReading>& rear, double turn_rate,
                                  int committed_turn) {
  StrategyResult out = decide(ap, q, nominal, neighbours, rear, turn_rate, committed_turn);
  if (!ap.obstacles_as_neighbours)
    out.cmd.u = obstacle_speed_bound(ap, q, out.cmd.u, neighbours, out.obstacle_bound);
  return out;
}

}  // namespace covsim
