// Optional safety layer (mode: safe): a decentralised control barrier function filter on the
// unicycle's (u, omega) through a look-ahead point, after Wang, Ames and Egerstedt, "Safety
// barrier certificates for collisions-free multirobot systems", IEEE T-RO 33(3), 2017, and
// the Robotarium's unicycle certificates (Wilson et al., "The Robotarium", IEEE Control
// Systems 40(1), 2020). The point p = x + l (cos th, sin th) moves as a single integrator,
// p' = u e + l omega n, so every barrier is linear in (u, omega): the filter can steer, not
// only brake.
#pragma once

#include <optional>
#include <vector>

#include "core/coverage_law.hpp"
#include "core/geometry.hpp"
#include "core/robot_profile.hpp"
#include "core/strategy.hpp"

namespace covsim {

/// h = |p_i - p_j|^2 - (r + margin + 2 l)^2 for a pair of robots, on their look-ahead points
/// (so that the centres stay r + margin apart whatever the headings, and the pair can steer
/// round each other); |x - c|^2 - (r_o + r + margin)^2 for an obstacle and the axle's
/// distance to D's edge minus (body radius + margin) for the arena, on the axle (static
/// things do not need steering from the barrier, and a look-ahead barrier beside them would
/// forbid turning in place). Each robot keeps dh/dt >= -gamma h for its own share (half for
/// robot pairs, all for obstacles and the arena).
struct SafetyParams {
  double r = 3.0;           ///< the guaranteed separation, metres
  double margin = 0.05;     ///< extra metres that absorb the time discretisation
  double gamma = 2.0;       ///< 1/s: how fast the barrier lets a pair close in
  double lookahead = 0.25;  ///< l, metres ahead of the axle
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
  /// When infeasible, which kinds of barrier could not be met together (robot pairs,
  /// obstacles, the arena); the command then relaxes all barriers by the least common slack
  /// that the limits can meet: it restores separation as fast as the robot can.
  bool infeasible_robot = false, infeasible_obstacle = false, infeasible_arena = false;
};

/// The command nearest to the nominal (in the look-ahead point's velocity) that meets every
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
