// A robot profile: the differential-drive platform a scene's robots are, and the limits its
// drive puts on the controller's unicycle command (u, omega).
#pragma once

#include <string>
#include <vector>

#include "core/command.hpp"

namespace covsim {

/// A differential-drive robot. `ideal` is the paper's instant unicycle: no wheels, no limits,
/// any command reached at once (the drive fields are unused).
struct RobotProfile {
  std::string name = "jackal";
  bool ideal = false;
  double wheel_radius = 0.098;             ///< m
  double track_width = 0.37559;            ///< m, between the wheels' contact lines
  double max_wheel_speed = 20.4;           ///< rad/s, either wheel
  double max_linear_acceleration = 20.0;   ///< m/s^2
  double max_angular_acceleration = 25.0;  ///< rad/s^2
  double mass = 17.0;                      ///< kg
  double body_radius = 0.333;              ///< m, the disc about the axis that holds the chassis
};

/// The shipped profiles, by name: ideal, turtlebot3_burger, jackal, husky (assets/README.md
/// cites each platform's public specification).
const std::vector<RobotProfile>& builtin_profiles();
/// The profile called `name`, or nullptr.
const RobotProfile* find_profile(const std::string& name);

/// The fastest forward (and backward) speed of the profile, m/s: both wheels at full speed.
double max_speed(const RobotProfile& p);
/// The fastest turn in place, rad/s: the wheels at full speed in opposite directions.
double max_turn_rate(const RobotProfile& p);

/// What the drive made of a wanted command over one step.
struct DriveCommand {
  Command cmd;               ///< what the robot does over the step
  bool speed_bound = false;  ///< a wheel speed saturated (the curvature u / omega kept)
  bool accel_bound = false;  ///< the change from the last step's command was cut
};

/// Unicycle -> wheel speeds, scaled down together so that no wheel exceeds its top speed
/// (which keeps the commanded curvature), then the change from `previous` (the command of
/// the last step) cut to the acceleration limits over dt, along the same direction in (u,
/// omega) so that the path's bend is kept as well as it can be. The ideal profile passes the
/// command through.
DriveCommand drive_command(const RobotProfile& p, const Command& previous, const Command& wanted,
                           double dt);

}  // namespace covsim
