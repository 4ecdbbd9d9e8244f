// A robot profile: the differential-drive platform a scene's robots are, and the limits its
// drive puts on the controller's unicycle command (u, omega).
#pragma once

#include <string>
#include <vector>

#include "covsim/core/command.hpp"

namespace covsim {

/// Standard gravity, m/s^2: the tyres' traction is mu m g.
inline constexpr double kGravity = 9.81;

/// A differential-drive robot. `ideal` is the paper's instant unicycle: no wheels, no limits,
/// any command reached at once (the drive fields are unused). The defaults are the jackal's.
struct RobotProfile {
  std::string name = "jackal";
  bool ideal = false;
  double wheel_radius = 0.098;   ///< m
  double track_width = 0.37559;  ///< m, between the wheels' contact lines
  /// A skid-steer drive turns slower than its track says, its tyres sliding sideways: the
  /// wheel speeds of a turn use track_width x this (ros2_control diff_drive_controller's
  /// wheel_separation_multiplier). 1 for a drive that turns on its wheels' contact lines.
  double wheel_separation_multiplier = 1.5;
  double max_wheel_speed = 2.0 / 0.098;   ///< rad/s, either wheel
  double max_linear_velocity = 2.0;       ///< m/s, top |u| (the maker's velocity limit)
  double max_angular_velocity = 4.0;      ///< rad/s, top |omega| (the maker's velocity limit)
  double max_linear_acceleration = 2.0;   ///< m/s^2, speeding up; at most traction x g
  double max_linear_deceleration = 4.0;   ///< m/s^2, braking (abs(u) falling); at most traction x g
  double max_angular_acceleration = 4.0;  ///< rad/s^2, at most traction x g / (track_width / 2)
  double traction = 0.8;                  ///< mu, tyre on floor (Bullet world: across the heading)
  double mass = 17.0;                     ///< kg
  double body_radius = 0.333;             ///< m, the disc about the axis that holds the chassis
};

/// The shipped profiles, by name: ideal, turtlebot3_burger, jackal, husky (assets/README.md
/// cites each platform's public specification and its maker's ROS 2 configuration).
const std::vector<RobotProfile>& builtin_profiles();
/// The profile called `name`, or nullptr.
const RobotProfile* find_profile(const std::string& name);

/// The track the wheel speeds of a turn see, m: track_width x wheel_separation_multiplier.
double effective_track(const RobotProfile& p);
/// The fastest forward (and backward) speed of the profile, m/s: both wheels at full speed,
/// or the velocity limit where that is lower.
double max_speed(const RobotProfile& p);
/// The fastest turn in place, rad/s: the wheels at full speed in opposite directions over the
/// effective track, or the angular velocity limit where that is lower.
double max_turn_rate(const RobotProfile& p);
/// The largest acceleration the tyres can transmit, m/s^2: traction x g. The linear
/// acceleration limit is at most this, and so is the tangential acceleration of the wheels'
/// contact lines turning in place (max_angular_acceleration x track_width / 2).
double traction_acceleration(const RobotProfile& p);

/// What the drive made of a wanted command over one step.
struct DriveCommand {
  Command cmd;  ///< what the robot does over the step
  /// A wheel speed or a velocity limit saturated (the curvature u / omega kept).
  bool speed_bound = false;
  bool accel_bound = false;  ///< the change from the last step's command was cut
};

/// Unicycle -> wheel speeds over the effective track, then u and omega scaled down together,
/// by the one factor that keeps every wheel within its top speed, |u| within
/// max_linear_velocity and |omega| within max_angular_velocity (which keeps the commanded
/// curvature); then the change from `previous` (the command of the last step) cut to the
/// acceleration limits over dt, along the same direction in (u, omega) so that the path's
/// bend is kept as well as it can be. A change of u towards the other sign of previous.u is
/// braking, limited by max_linear_deceleration (past zero too, within the step); any other,
/// by max_linear_acceleration. The ideal profile passes the command through.
DriveCommand drive_command(const RobotProfile& p, const Command& previous, const Command& wanted,
                           double dt);

}  // namespace covsim
