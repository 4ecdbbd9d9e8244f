// The switching strategy (26)-(27): which command an agent applies, given its coverage
// command, the neighbours in its forward footprint and its rear readings.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/avoidance.hpp"
#include "core/coverage_law.hpp"
#include "core/geometry.hpp"

namespace covsim {

/// Another agent or an obstacle as the agent perceives it. An obstacle is a neighbour that
/// does not move (velocity zero) with a radius.
struct Neighbour {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< last known, m/s
  double radius = 0.0;                                 ///< obstacle radius, 0 for agents
  int id = -1;                                         ///< robot index or obstacle index
  bool is_obstacle = false;
};

/// One ray of the rear proximity fan: range to the first object hit, metres.
struct RearReading {
  double bearing = 0.0;  ///< in the body frame, |bearing| > pi - alpha
  std::optional<double> range;
  HitKind kind = HitKind::none;  ///< what the ray hit
  int id = -1;                   ///< robot, obstacle or wall index
};

/// What the strategy decided, for logs and tests.
enum class StrategyCase {
  coverage,      ///< sigma = 1 for all neighbours in view: (u_cov, omega_cov)
  avoid,         ///< 0 < sigma < 1: (u_av, omega_av)
  avoid_ahead,   ///< sigma = 0: (u_av, omega_cov)
  rear_blocked,  ///< must back away but the rear footprint is occupied: stop and turn away
};

struct StrategyResult {
  Command cmd;
  StrategyCase which = StrategyCase::coverage;
  int neighbour = -1;  ///< index into the neighbour list of the one that decided, or -1
};

/// The rear rule: an agent never backs into an object its rear fan sees nearer than the
/// rear stop distance (R_d, the detection radius). It stops (u = 0) and turns in place
/// away from the forward neighbour at `turn_rate` rad/s, so that the neighbour leaves its
/// cone and the coverage law resumes.
bool rear_blocked(const std::vector<RearReading>& rear, double stop_distance);

/// Applies (26)-(27) for an agent at pose q. Of several neighbours in view, the one nearest
/// to its safety radius decides. (27b) uses the agent's commanded velocity u_av (cos th,
/// sin th) and the neighbour's last known velocity.
StrategyResult switching_strategy(const AvoidanceParams& ap, const Pose& q, const Command& nominal,
                                  const std::vector<Neighbour>& neighbours,
                                  const std::vector<RearReading>& rear, double turn_rate);

/// Neighbours in the forward footprint: d < R_d (pair radii) and |phi| < alpha.
bool in_view(const AvoidanceParams& ap, const Pose& q, const Neighbour& n);

}  // namespace covsim
