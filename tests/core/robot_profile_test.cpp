// The shipped profiles hold their makers' published numbers; the drive's limits: wheel speeds
// and velocity limits saturate together (the path's curvature is kept), the change per step is
// cut to the acceleration limits, the ideal profile passes everything.
#include "covsim/core/robot_profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "covsim/core/unicycle.hpp"

namespace covsim {
namespace {

const RobotProfile& jackal() { return *find_profile("jackal"); }

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// The table of assets/README.md, "Robot profiles": each number as its maker publishes it
// (the datasheet, or the maker's ROS 2 configuration named there).
struct Published {
  const char* name;
  double wheel_radius, track_width, multiplier;  // m, m, -
  double top_speed, top_turn_rate;               // m/s, rad/s
  double accel, decel, angular_accel;            // m/s^2, m/s^2, rad/s^2
  double mass, footprint_x, footprint_y;         // kg, m, m
};
const Published kPublished[] = {
    {"turtlebot3_burger", 0.033, 0.160, 1.0, 0.22, 2.84, 2.5, 2.5, 3.2, 1.0, 0.138, 0.178},
    {"jackal", 0.098, 0.37559, 1.5, 2.0, 4.0, 2.0, 4.0, 4.0, 17.0, 0.508, 0.430},
    {"husky", 0.1651, 0.555, 1.875, 1.0, 1.0, 1.0, 1.0, 1.0, 50.0, 0.990, 0.670},
};

TEST(RobotProfile, ShipsTheIdealUnicycleAndThreePlatforms) {
  ASSERT_NE(find_profile("ideal"), nullptr);
  EXPECT_TRUE(find_profile("ideal")->ideal);
  ASSERT_EQ(builtin_profiles().size(), 4u);
  for (const Published& row : kPublished) {
    const RobotProfile* p = find_profile(row.name);
    ASSERT_NE(p, nullptr) << row.name;
    EXPECT_FALSE(p->ideal);
    // The wheels sit inside the body.
    EXPECT_GT(p->body_radius, 0.5 * p->track_width) << row.name;
  }
  EXPECT_EQ(find_profile("roomba"), nullptr);
  // The struct's defaults are the default platform's.
  const RobotProfile d;
  const RobotProfile& j = jackal();
  EXPECT_EQ(d.name, j.name);
  EXPECT_EQ(d.wheel_radius, j.wheel_radius);
  EXPECT_EQ(d.track_width, j.track_width);
  EXPECT_EQ(d.wheel_separation_multiplier, j.wheel_separation_multiplier);
  EXPECT_EQ(d.max_wheel_speed, j.max_wheel_speed);
  EXPECT_EQ(d.max_linear_velocity, j.max_linear_velocity);
  EXPECT_EQ(d.max_angular_velocity, j.max_angular_velocity);
  EXPECT_EQ(d.max_linear_acceleration, j.max_linear_acceleration);
  EXPECT_EQ(d.max_linear_deceleration, j.max_linear_deceleration);
  EXPECT_EQ(d.max_angular_acceleration, j.max_angular_acceleration);
  EXPECT_EQ(d.traction, j.traction);
  EXPECT_EQ(d.mass, j.mass);
  EXPECT_EQ(d.body_radius, j.body_radius);
}

TEST(RobotProfile, FieldsAreThePublishedNumbers) {
  for (const Published& row : kPublished) {
    SCOPED_TRACE(row.name);
    const RobotProfile& p = *find_profile(row.name);
    EXPECT_EQ(p.wheel_radius, row.wheel_radius);
    EXPECT_EQ(p.track_width, row.track_width);
    EXPECT_EQ(p.wheel_separation_multiplier, row.multiplier);
    EXPECT_EQ(p.max_linear_velocity, row.top_speed);
    EXPECT_EQ(p.max_angular_velocity, row.top_turn_rate);
    EXPECT_EQ(p.max_linear_acceleration, row.accel);
    EXPECT_EQ(p.max_linear_deceleration, row.decel);
    EXPECT_EQ(p.max_angular_acceleration, row.angular_accel);
    EXPECT_EQ(p.mass, row.mass);
    EXPECT_EQ(p.traction, 0.8);  // covsim's rubber on a dry floor, for every platform
    // Half the footprint's diagonal, to the millimetre.
    EXPECT_NEAR(p.body_radius, 0.5 * std::hypot(row.footprint_x, row.footprint_y), 5e-4);
    EXPECT_DOUBLE_EQ(effective_track(p), row.track_width * row.multiplier);
    // What the drive does comes out as published: the top speed, and the top turn in place.
    EXPECT_NEAR(max_speed(p), row.top_speed, 1e-12);
    EXPECT_NEAR(max_turn_rate(p), row.top_turn_rate, 1e-12);
    // The top wheel speed is the slowest that reaches both.
    const double needed = std::max(row.top_speed, 0.5 * row.top_turn_rate * effective_track(p));
    EXPECT_NEAR(p.wheel_radius * p.max_wheel_speed, needed, 1e-12);
  }
  // The reviewer's numbers: the jackal turned at 5.64 rad/s and the burger at 2.75 rad/s.
  EXPECT_EQ(max_turn_rate(jackal()), 4.0);
  EXPECT_NEAR(max_turn_rate(*find_profile("turtlebot3_burger")), 2.84, 1e-12);
}

TEST(RobotProfile, AccelerationsAreWithinTheTyresTraction) {
  for (const RobotProfile& p : builtin_profiles()) {
    if (p.ideal) continue;
    SCOPED_TRACE(p.name);
    const double grip = p.traction * 9.81;
    EXPECT_DOUBLE_EQ(traction_acceleration(p), grip);
    EXPECT_LE(p.max_linear_acceleration, grip);
    EXPECT_LE(p.max_linear_deceleration, grip);
    // Turning in place, the wheels' contact lines accelerate at alpha x track / 2.
    EXPECT_LE(p.max_angular_acceleration * 0.5 * p.track_width, grip);
  }
}

TEST(DriveCommand, IdealPassesAnyCommand) {
  const Command wanted{-10.56, 7.0};
  const DriveCommand d = drive_command(*find_profile("ideal"), {0.4, 0.0}, wanted, 0.01);
  EXPECT_EQ(d.cmd.u, wanted.u);
  EXPECT_EQ(d.cmd.omega, wanted.omega);
  EXPECT_FALSE(d.speed_bound || d.accel_bound);
}

// The wheel speeds of a command over the profile's effective track, rad/s.
std::pair<double, double> wheels(const RobotProfile& p, const Command& c) {
  const double half = 0.5 * effective_track(p);
  return {(c.u - half * c.omega) / p.wheel_radius, (c.u + half * c.omega) / p.wheel_radius};
}

double fastest_wheel(const RobotProfile& p, const Command& c) {
  const auto [left, right] = wheels(p, c);
  return std::max(std::abs(left), std::abs(right));
}

TEST(DriveCommand, SaturationKeepsTheCurvature) {
  for (const RobotProfile& shipped : builtin_profiles()) {
    if (shipped.ideal) continue;
    SCOPED_TRACE(shipped.name);
    RobotProfile p = shipped;
    p.max_linear_acceleration = p.max_angular_acceleration = 1e9;  // speed limits alone
    std::mt19937 rng(7);
    for (int k = 0; k < 400; ++k) {
      const Command wanted{uniform(rng, -12, 12), uniform(rng, -20, 20)};
      const DriveCommand d = drive_command(p, {}, wanted, 0.01);
      EXPECT_LE(fastest_wheel(p, d.cmd), p.max_wheel_speed * (1 + 1e-12));
      EXPECT_LE(std::abs(d.cmd.u), p.max_linear_velocity * (1 + 1e-12));
      EXPECT_LE(std::abs(d.cmd.omega), p.max_angular_velocity * (1 + 1e-12));
      // Same direction in (u, omega): the same arc, only slower.
      EXPECT_NEAR(d.cmd.u * wanted.omega - d.cmd.omega * wanted.u, 0.0, 1e-9);
      EXPECT_GE(d.cmd.u * wanted.u, 0.0);
      EXPECT_GE(d.cmd.omega * wanted.omega, 0.0);
      const bool over = fastest_wheel(p, wanted) > p.max_wheel_speed ||
                        std::abs(wanted.u) > p.max_linear_velocity ||
                        std::abs(wanted.omega) > p.max_angular_velocity;
      EXPECT_EQ(d.speed_bound, over);
      // No deeper than it must be: one of the limits is met exactly.
      if (over) {
        EXPECT_TRUE(std::abs(fastest_wheel(p, d.cmd) - p.max_wheel_speed) <
                        1e-9 * p.max_wheel_speed ||
                    std::abs(std::abs(d.cmd.u) - p.max_linear_velocity) < 1e-12 ||
                    std::abs(std::abs(d.cmd.omega) - p.max_angular_velocity) < 1e-12);
      }
    }
  }
}

TEST(DriveCommand, TheJackalTurnsInPlaceAtItsPublishedFourRadiansASecond) {
  const RobotProfile& p = jackal();
  Command c{};
  for (int k = 0; k < 500; ++k) c = drive_command(p, c, {0.0, 25.0}, 0.01).cmd;
  EXPECT_DOUBLE_EQ(c.omega, 4.0);
  EXPECT_EQ(c.u, 0.0);
  // The wheels then turn at 4 x 0.5634 / 2 / 0.098 = 11.5 rad/s, short of their 20.4.
  EXPECT_LT(fastest_wheel(p, c), p.max_wheel_speed);
}

// A property of every profile: whatever a controller asks, step after step from rest, no
// command leaves the wheels', the velocity limits' or the acceleration limits' bounds.
TEST(DriveCommand, RandomCommandsNeverExceedTheCaps) {
  for (const RobotProfile& p : builtin_profiles()) {
    if (p.ideal) continue;
    SCOPED_TRACE(p.name);
    std::mt19937 rng(11);
    Command c{};
    int speed_binds = 0, accel_binds = 0;
    for (int k = 0; k < 20000; ++k) {
      // Mostly commands near the limits, some far beyond them, some hostile.
      Command wanted;
      switch (k % 4) {
        case 0:
          wanted = {uniform(rng, -1.5, 1.5) * max_speed(p),
                    uniform(rng, -1.5, 1.5) * max_turn_rate(p)};
          break;
        case 1:
          wanted = {uniform(rng, -20, 20), uniform(rng, -50, 50)};
          break;
        case 2:
          wanted = {uniform(rng, -1e6, 1e6), 0.0};
          break;
        default:
          wanted = {0.0, uniform(rng, -1e6, 1e6)};
          break;
      }
      const double dt = uniform(rng, 0.001, 0.1);
      const DriveCommand d = drive_command(p, c, wanted, dt);
      const double tol = 1 + 1e-9;
      ASSERT_LE(std::abs(d.cmd.u), p.max_linear_velocity * tol) << k;
      ASSERT_LE(std::abs(d.cmd.omega), p.max_angular_velocity * tol) << k;
      ASSERT_LE(std::abs(d.cmd.u), max_speed(p) * tol) << k;
      ASSERT_LE(std::abs(d.cmd.omega), max_turn_rate(p) * tol) << k;
      ASSERT_LE(fastest_wheel(p, d.cmd), p.max_wheel_speed * tol) << k;
      const bool braking = (d.cmd.u - c.u) * c.u < 0.0;
      const double a = braking ? p.max_linear_deceleration : p.max_linear_acceleration;
      ASSERT_LE(std::abs(d.cmd.u - c.u), a * dt * tol) << k;
      ASSERT_LE(std::abs(d.cmd.omega - c.omega), p.max_angular_acceleration * dt * tol) << k;
      ASSERT_LE(std::abs(d.cmd.u - c.u) / dt, traction_acceleration(p)) << k;
      speed_binds += d.speed_bound ? 1 : 0;
      accel_binds += d.accel_bound ? 1 : 0;
      c = d.cmd;
    }
    // The property was tested where it matters: both kinds of limit bound often.
    EXPECT_GT(speed_binds, 5000);
    EXPECT_GT(accel_binds, 5000);
  }
}

TEST(DriveCommand, PaperBackingSpeedIsCutToWhatTheRobotCanDo) {
  // The paper's u_av = -k_i = -10.56 m/s from a coverage speed of 0.4 m/s.
  const RobotProfile& p = jackal();
  Command c{0.4, 0.0};
  double t = 0.0;
  while (c.u > -max_speed(p) + 1e-9 && t < 10.0) {
    const DriveCommand d = drive_command(p, c, {-10.56, 0.0}, 0.01);
    const double a = c.u > 0.0 ? p.max_linear_deceleration : p.max_linear_acceleration;
    EXPECT_LE(std::abs(d.cmd.u - c.u), a * 0.01 * (1 + 1e-12));
    EXPECT_TRUE(d.accel_bound || d.speed_bound);
    c = d.cmd;
    t += 0.01;
  }
  EXPECT_NEAR(c.u, -max_speed(p), 1e-9);
  // Braking from 0.4 m/s at 4 m/s^2 takes 0.1 s, backing up to 2 m/s at 2 m/s^2 1 s more.
  EXPECT_NEAR(t, 1.1, 0.011);
}

TEST(DriveCommand, BrakingHasItsOwnLimit) {
  // The jackal speeds up at 2 m/s^2 and brakes at 4 m/s^2, forwards and backwards.
  const RobotProfile& p = jackal();
  for (const double sign : {1.0, -1.0}) {
    Command c{};
    int steps = 0;
    while (std::abs(c.u) < 2.0 - 1e-9 && steps < 1000) {
      c = drive_command(p, c, {sign * 2.0, 0.0}, 0.01).cmd;
      ++steps;
    }
    EXPECT_EQ(steps, 100) << sign;  // 1 s
    steps = 0;
    while (std::abs(c.u) > 1e-9 && steps < 1000) {
      c = drive_command(p, c, {0.0, 0.0}, 0.01).cmd;
      ++steps;
    }
    EXPECT_EQ(steps, 50) << sign;  // 0.5 s
  }
  // A reversal within one step: braking past zero is limited by the braking limit.
  const DriveCommand r = drive_command(p, {0.01, 0.0}, {-2.0, 0.0}, 0.01);
  EXPECT_NEAR(r.cmd.u, 0.01 - 0.04, 1e-12);
}

TEST(DriveCommand, AccelerationCutKeepsTheDirectionOfTheChange) {
  const RobotProfile& p = *find_profile("husky");
  const Command prev{0.2, 0.1};
  const Command wanted{0.4, -0.5};  // within the wheels' speeds and the velocity limits
  ASSERT_FALSE(drive_command(p, wanted, wanted, 0.01).speed_bound);
  const DriveCommand d = drive_command(p, prev, wanted, 0.01);
  ASSERT_TRUE(d.accel_bound);
  const double du = d.cmd.u - prev.u, dw = d.cmd.omega - prev.omega;
  EXPECT_NEAR(du * (wanted.omega - prev.omega) - dw * (wanted.u - prev.u), 0.0, 1e-12);
  EXPECT_LE(std::abs(du), p.max_linear_acceleration * 0.01 + 1e-12);
  EXPECT_LE(std::abs(dw), p.max_angular_acceleration * 0.01 + 1e-12);
  // One of the two limits is met exactly: the cut is no deeper than it must be.
  EXPECT_TRUE(std::abs(std::abs(dw) - p.max_angular_acceleration * 0.01) < 1e-12 ||
              std::abs(std::abs(du) - p.max_linear_acceleration * 0.01) < 1e-12);
}

TEST(GoTo, NeverBacksUpAndTurnsTowardsTheTarget) {
  const Command ahead = go_to({0, 0, 0}, {5, 0}, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(ahead.u, 1.0);
  EXPECT_DOUBLE_EQ(ahead.omega, 0.0);
  const Command behind = go_to({0, 0, 0}, {-5, 0.001}, 1.0, 2.0);
  EXPECT_EQ(behind.u, 0.0);
  EXPECT_GT(behind.omega, 0.0);
  const Command near = go_to({0, 0, 0}, {0.1, 0}, 1.0, 2.0);
  EXPECT_NEAR(near.u, 0.1, 1e-12);  // slows on arrival
}

}  // namespace
}  // namespace covsim
