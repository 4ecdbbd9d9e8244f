// The switching strategy (26)-(27): which command an agent applies, given its coverage
// command, the neighbours in its forward footprint and its rear readings.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "covsim/core/avoidance.hpp"
#include "covsim/core/coverage_law.hpp"
#include "covsim/core/geometry.hpp"

namespace covsim {

/// Another agent or an obstacle as the agent perceives it. An obstacle is a neighbour that
/// does not move (velocity zero) with a radius.
struct Neighbour {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< last known, m/s
  double radius = 0.0;                                 ///< obstacle radius, 0 for agents
  double heading = 0.0;  ///< an agent's last known heading, rad (the safety layer's look-ahead)
  int id = -1;           ///< robot index or obstacle index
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

/// The case's name in logs: coverage, avoid, avoid_ahead, rear_blocked.
const char* to_string(StrategyCase c);

struct StrategyResult {
  Command cmd;
  StrategyCase which = StrategyCase::coverage;
  int neighbour = -1;           ///< index into the neighbour list of the one that decided, or -1
  int turn = 0;                 ///< rear_blocked: the direction turned, +1 left, -1 right
  bool obstacle_bound = false;  ///< an obstacle's surface rule cut u
};

/// The rear rule: an agent never backs into an object its rear fan sees nearer than the
/// rear stop distance (R_d, the detection radius). It stops (u = 0) and turns in place
/// away from the forward neighbour at `turn_rate` rad/s, so that the neighbour leaves its
/// cone and the coverage law resumes. Once it has chosen a direction it keeps it
/// (`committed_turn`) while it stays blocked: with neighbours at both edges of its cone the
/// nearer one changes as it turns, and choosing afresh each step would turn it back and forth
/// for ever; turning one way sweeps every neighbour out of the cone within 2 alpha + the
/// neighbours' spread.
bool rear_blocked(const std::vector<RearReading>& rear, double stop_distance);

/// Applies (26)-(27) for an agent at pose q. Of several neighbours in view, the one nearest
/// to its safety radius decides. (27b) uses the agent's commanded velocity u_av (cos th,
/// sin th) and the neighbour's last known velocity. `committed_turn` is the direction of the
/// last step's rear_blocked turn (0 if it was not blocked).
StrategyResult switching_strategy(const AvoidanceParams& ap, const Pose& q, const Command& nominal,
                                  const std::vector<Neighbour>& neighbours,
                                  const std::vector<RearReading>& rear, double turn_rate,
                                  int committed_turn = 0);

/// The obstacles' surface rule (AvoidanceParams::obstacles_as_neighbours false): u cut so
/// that u cos(phi_o) <= obstacle_gain (gap_o - r) for every obstacle o within R_d of its
/// surface; u = 0 if the cuts contradict.
double obstacle_speed_bound(const AvoidanceParams& ap, const Pose& q, double u,
                            const std::vector<Neighbour>& neighbours, bool& bound);

/// Neighbours in the forward footprint: d < R_d (pair radii) and |phi| < alpha.
bool in_view(const AvoidanceParams& ap, const Pose& q, const Neighbour& n);

}  // namespace covsim
