#include "core/robot_profile.hpp"

#include <algorithm>
#include <cmath>

namespace covsim {

namespace {

// Top wheel speed from the platform's published top speed: v_max / wheel radius.
RobotProfile platform(const char* name, double wheel_radius, double track, double top_speed,
                      double accel, double angular_accel, double mass, double body_radius) {
  RobotProfile p;
  p.name = name;
  p.wheel_radius = wheel_radius;
  p.track_width = track;
  p.max_wheel_speed = top_speed / wheel_radius;
  p.max_linear_acceleration = accel;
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
  // Sources and the derivation of each number: assets/README.md, "Robot profiles".
  return {
      ideal,
      platform("turtlebot3_burger", 0.033, 0.160, 0.22, 2.5, 3.2, 1.0, 0.113),
      platform("jackal", 0.098, 0.37559, 2.0, 20.0, 25.0, 17.0, 0.333),
      platform("husky", 0.1651, 0.555, 1.0, 3.0, 6.0, 50.0, 0.598),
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

double max_speed(const RobotProfile& p) { return p.wheel_radius * p.max_wheel_speed; }

double max_turn_rate(const RobotProfile& p) {
  return 2.0 * p.wheel_radius * p.max_wheel_speed / p.track_width;
}

DriveCommand drive_command(const RobotProfile& p, const Command& previous, const Command& wanted,
                           double dt) {
  DriveCommand out{wanted, false, false};
  if (p.ideal) return out;
  // Wheel speeds (rad/s) of the unicycle command; one common factor keeps u / omega.
  const double half = 0.5 * p.track_width;
  const double left = (wanted.u - half * wanted.omega) / p.wheel_radius;
  const double right = (wanted.u + half * wanted.omega) / p.wheel_radius;
  const double fastest = std::max(std::abs(left), std::abs(right));
  if (fastest > p.max_wheel_speed) {
    const double s = p.max_wheel_speed / fastest;
    out.cmd.u *= s;
    out.cmd.omega *= s;
    out.speed_bound = true;
  }
  // One factor for both changes: the step moves straight towards the command in (u, omega).
  const double du = out.cmd.u - previous.u;
  const double dw = out.cmd.omega - previous.omega;
  double lambda = 1.0;
  if (std::abs(du) > p.max_linear_acceleration * dt)
    lambda = std::min(lambda, p.max_linear_acceleration * dt / std::abs(du));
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
