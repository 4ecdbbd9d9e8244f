// Optional safety layer (mode: safe): a decentralised barrier filter on the unicycle's (u,
// omega), after Wang, Ames and Egerstedt, "Safety barrier certificates for collisions-free
// multirobot systems", IEEE T-RO 33(3), 2017: every barrier bounds how fast the robot closes a
// gap by the speed from which it can still brake to a stop within it, at the drive's own
// deceleration, so that a command meeting the barriers exists within the profile's speed and
// acceleration limits at every step (by construction for one barrier; see braking_budget for
// what it leaves open). The barriers count every heading the robot will pass through before
// its turn can stop. Robot pairs act through a look-ahead point l ahead of the axle (Wilson
// et al., "The Robotarium", IEEE Control Systems 40(1), 2020), which moves as p' = u e + l
// omega n, so the filter can steer a pair round each other, not only brake.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "covsim/core/coverage_law.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/robot_profile.hpp"
#include "covsim/core/strategy.hpp"

namespace covsim {

/// The gap g = |p_i - p_j| - (r + margin + 2 l) for a pair of robots, on their look-ahead
/// points p = x + l (cos th, sin th) (so that the centres stay r + margin apart whatever the
/// headings, and the pair can steer round each other); |x - c| - (r_o + r + margin) for an
/// obstacle and the axle's distance to D's edge minus (body radius + margin) for the arena,
/// on the axle (a turn in place beside them moves nothing). Each robot closes a gap no faster
/// than its share (half for robot pairs, all for obstacles and the arena) of
/// closing_speed_bound(g), for every heading of its turn's arc.
struct SafetyParams {
  double r = 3.0;           ///< the guaranteed separation, metres
  double margin = 0.05;     ///< extra metres that absorb the time discretisation
  double gamma = 2.0;       ///< 1/s: the closing speed per metre of gap, at most
  double lookahead = 0.25;  ///< l, metres ahead of the axle (the QP weighs omega as l omega)
  /// Deadlock rule: a robot that wants to move but is held below `deadlock_speed` by a
  /// binding barrier for `deadlock_time` seconds turns its wish to the right by
  /// `escape_angle` for `escape_time` seconds (every robot keeps right, so a symmetric jam
  /// unwinds the same way whoever is in it); if it is held again at once, by twice that, then
  /// three times (a robot wedged between two obstacles' barriers backs out).
  double deadlock_speed = 0.05;              ///< m/s
  double deadlock_time = 2.0;                ///< s
  double escape_time = 3.0;                  ///< s
  double escape_angle = 1.0471975511965976;  ///< rad (60 degrees)
};

/// What one robot's filter knows besides its neighbours.
struct SafetyInput {
  Pose q;
  Command nominal;   ///< what the controller asks
  Command previous;  ///< applied over the last step: the acceleration limits start there
  double dt = 0.01;
  double body_radius = 0.4;
  std::optional<Domain> arena;  ///< the body stays inside it
  std::optional<double> u_max;  ///< the scene's extra limits
  std::optional<double> omega_max;
  bool escape = false;        ///< the deadlock rule is on: the wish is turned right
  double escape_angle = 0.0;  ///< by this much (escape_angle(sp, state))
};

struct SafetyResult {
  Command cmd;
  bool modified = false;  ///< the layer changed the command
  bool binding = false;   ///< a barrier is active at the command
  bool feasible = true;   ///< false: no command met every barrier within the limits
  /// A barrier asked for more than the limits could give on its own, and was cut to what
  /// they can give (the drive brakes, or opens the gap, as hard as it can).
  bool capped = false;
  /// When infeasible, which kinds of barrier could not be met together (robot pairs,
  /// obstacles, the arena); the command then relaxes all barriers by the least common slack
  /// that the limits can meet: it restores separation as fast as the robot can.
  bool infeasible_robot = false, infeasible_obstacle = false, infeasible_arena = false;
};

/// The band, m, beyond r + margin in which a barrier holds a gap without asking to open it:
/// the integration's and the contact solver's error (a few 1e-5 m in the Bullet world) stays
/// inside it, so it neither crosses r + margin nor pits two barriers' demands to open their
/// gaps against each other in a pocket between them.
inline constexpr double kBarrierHold = 1e-3;

/// The fastest speed, m/s, at which a robot may close a gap g (metres beyond what a barrier
/// keeps) over the next step, with G = g - kBarrierHold: the least of gamma G, so that it
/// eases in, and the speed v from which braking at `deceleration` after the step still stops
/// within G, v dt + v^2 / (2 deceleration) = G (Wang, Ames and Egerstedt's braking-distance
/// barrier, in discrete time). Riding the bound asks for at most 2 x `deceleration` (where
/// the two meet, at G = 2 deceleration / gamma^2), and for exactly `deceleration` beyond. In
/// the hold band (0 <= g <= kBarrierHold) it is 0; inside (g < 0) gamma g: the robot must open
/// the gap. An infinite deceleration (the ideal profile) leaves gamma G.
double closing_speed_bound(double g, double gamma, double deceleration, double dt);

/// The decelerations, m/s^2, the barriers plan with: half of what the drive can brake, the
/// axle's by u alone (obstacles, the arena) and the look-ahead point's by u and by l omega
/// (robot pairs: the least of the two). The other half is the reserve for what the closing
/// speed bounds do not see: a turn that speeds up, the neighbour's own motion, the body's
/// slip in the Bullet world.
struct BrakingBudget {
  double axle = 0.0;
  double point = 0.0;
};
BrakingBudget braking_budget(const RobotProfile& p, double lookahead);

/// The headings a robot may pass through before its turn can stop, lo <= 0 <= hi radians
/// about `theta`: from now to where braking omega at the full angular acceleration ends,
/// from this step's slowest and fastest turn (omega -+ the step's change). While the turn
/// brakes that end does not move, so a bound met over the whole arc stays met by braking u
/// and omega together; a turn that speeds up moves it by the step's share, which the reserve
/// of braking_budget absorbs. The ideal robot stops at once: an empty arc.
struct HeadingArc {
  double theta = 0.0, lo = 0.0, hi = 0.0;
};
HeadingArc heading_arc(const RobotProfile& p, double theta, double omega, double dt);

/// The least and the greatest of cos(phi - direction of `towards`) over the arc's headings
/// phi: the share of u at which the axle closes on something that way.
std::pair<double, double> closing_range(const HeadingArc& arc, const Eigen::Vector2d& towards);

/// The command nearest to the nominal (in (u, l omega)) that meets every
/// barrier and the profile's wheel-speed, velocity and acceleration limits and the scene's
/// limits: a two-variable QP solved exactly by enumerating its vertices.
SafetyResult safety_filter(const SafetyParams& sp, const RobotProfile& profile,
                           const SafetyInput& in, const std::vector<Neighbour>& neighbours);

/// One robot's deadlock rule (SafetyParams::deadlock_*).
struct DeadlockState {
  double held_for = 0.0;       ///< s held near standstill by a barrier while wanting to move
  double escape_until = -1.0;  ///< the rule steers in steps that start before this time
  int streak = 0;              ///< escapes in a row that left the robot held again at once
};
/// The angle the wish is turned by now: escape_angle, twice it, three times it (the robot
/// backs out) for successive escapes that did not free it, then round again.
double escape_angle(const SafetyParams& sp, const DeadlockState& d);
inline bool escaping(const DeadlockState& d, double t) { return t < d.escape_until; }
/// After the filter of the step from t: counts the time held and starts the rule once it
/// reaches deadlock_time (returns true then). `wanted` is the command before the filter.
bool update_deadlock(const SafetyParams& sp, DeadlockState& d, const SafetyResult& r,
                     const Command& wanted, double t, double dt);

/// The nominal turned right by `angle` in the look-ahead point's velocity: the deadlock
/// rule's wish.
Command turned_right(const Command& nominal, double lookahead, double angle);

}  // namespace covsim
