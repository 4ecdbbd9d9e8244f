#include "covsim/core/robot_profile.hpp"

#include <algorithm>
#include <cmath>

namespace covsim {

namespace {

// A platform from its published numbers. No maker publishes a top wheel speed: it is the
// slowest that reaches both the published top speed and the published top turn rate,
// max(v_max, omega_max x effective track / 2) / wheel radius, so that max_speed() and
// max_turn_rate() come out as published (the burger's 0.22 m/s alone, 6.67 rad/s on its
// 0.033 m wheels, would turn it in place at 2.75 rad/s, not its 2.84 rad/s).
RobotProfile platform(const char* name, double wheel_radius, double track, double multiplier,
                      double top_speed, double top_turn_rate, double accel, double decel,
                      double angular_accel, double mass, double body_radius) {
  RobotProfile p;
  p.name = name;
  p.wheel_radius = wheel_radius;
  p.track_width = track;
  p.wheel_separation_multiplier = multiplier;
  p.max_wheel_speed = std::max(top_speed, 0.5 * top_turn_rate * track * multiplier) / wheel_radius;
  p.max_linear_velocity = top_speed;
  p.max_angular_velocity = top_turn_rate;
  p.max_linear_acceleration = accel;
  p.max_linear_deceleration = decel;
  p.max_angular_acceleration = angular_accel;
  p.mass = mass;
  p.body_radius = body_radius;
  return p;
}

std::vector<RobotProfile> make_profiles() {
  RobotProfile ideal;
  ideal.name = "ideal";
  ideal.ideal = true;
  ideal.mass = 10.0;
  ideal.body_radius = 0.4;
  // Sources of each number: assets/README.md, "Robot profiles" (the table there and the unit
  // test RobotProfile.FieldsAreThePublishedNumbers hold the same values).
  // name, wheel radius, track, multiplier, v_max, omega_max, a_max, braking, alpha_max, mass,
  // body.
  return {
      ideal,
      platform("turtlebot3_burger", 0.033, 0.160, 1.0, 0.22, 2.84, 2.5, 2.5, 3.2, 1.0, 0.113),
      platform("jackal", 0.098, 0.37559, 1.5, 2.0, 4.0, 2.0, 4.0, 4.0, 17.0, 0.333),
      platform("husky", 0.1651, 0.555, 1.875, 1.0, 1.0, 1.0, 1.0, 1.0, 50.0, 0.598),
  };
}

}  // namespace

const std::vector<RobotProfile>& builtin_profiles() {
  static const std::vector<RobotProfile> profiles = make_profiles();
  return profiles;
}

const RobotProfile* find_profile(const std::string& name) {
  for (const RobotProfile& p : builtin_profiles()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

double effective_track(const RobotProfile& p) {
  return p.track_width * p.wheel_separation_multiplier;
}

double max_speed(const RobotProfile& p) {
  return std::min(p.wheel_radius * p.max_wheel_speed, p.max_linear_velocity);
}

double max_turn_rate(const RobotProfile& p) {
  return std::min(2.0 * p.wheel_radius * p.max_wheel_speed / effective_track(p),
                  p.max_angular_velocity);
}

double traction_acceleration(const RobotProfile& p) { return p.traction * kGravity; }

DriveCommand drive_command(const RobotProfile& p, const Command& previous, const Command& wanted,
                           double dt) {
  DriveCommand out{wanted, false, false};
  if (p.ideal) return out;
  // Wheel speeds (rad/s) of the unicycle command over the effective track; one common factor
  // for the wheels and the velocity limits keeps u / omega.
  const double half = 0.5 * effective_track(p);
  const double left = (wanted.u - half * wanted.omega) / p.wheel_radius;
  const double right = (wanted.u + half * wanted.omega) / p.wheel_radius;
  const double fastest = std::max(std::abs(left), std::abs(right));
  double s = 1.0;
  if (fastest > p.max_wheel_speed) s = std::min(s, p.max_wheel_speed / fastest);
  if (std::abs(wanted.u) > p.max_linear_velocity)
    s = std::min(s, p.max_linear_velocity / std::abs(wanted.u));
  if (std::abs(wanted.omega) > p.max_angular_velocity)
    s = std::min(s, p.max_angular_velocity / std::abs(wanted.omega));
  if (s < 1.0) {
    out.cmd.u *= s;
    out.cmd.omega *= s;
    out.speed_bound = true;
  }
  // One factor for both changes: the step moves straight towards the command in (u, omega).
  const double du = out.cmd.u - previous.u;
  const double dw = out.cmd.omega - previous.omega;
  double lambda = 1.0;
  // Braking when u moves towards the other sign of the last step's u, else speeding up.
  const double du_max =
      (du * previous.u < 0.0 ? p.max_linear_deceleration : p.max_linear_acceleration) * dt;
  if (std::abs(du) > du_max) lambda = std::min(lambda, du_max / std::abs(du));
  if (std::abs(dw) > p.max_angular_acceleration * dt)
    lambda = std::min(lambda, p.max_angular_acceleration * dt / std::abs(dw));
  if (lambda < 1.0) {
    out.cmd.u = previous.u + lambda * du;
    out.cmd.omega = previous.omega + lambda * dw;
    out.accel_bound = true;
  }
  return out;
}

}  // namespace covsim
