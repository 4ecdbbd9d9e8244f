// The drive's limits: wheel speeds saturate together (the path's curvature is kept), the
// change per step is cut to the acceleration limits, the ideal profile passes everything.
#include "core/robot_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/unicycle.hpp"

namespace covsim {
namespace {

const RobotProfile& jackal() { return *find_profile("jackal"); }

TEST(RobotProfile, ShipsTheIdealUnicycleAndThreePlatforms) {
  ASSERT_NE(find_profile("ideal"), nullptr);
  EXPECT_TRUE(find_profile("ideal")->ideal);
  for (const char* name : {"turtlebot3_burger", "jackal", "husky"}) {
    const RobotProfile* p = find_profile(name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_FALSE(p->ideal);
    // The wheels sit inside the body.
    EXPECT_GT(p->body_radius, 0.5 * p->track_width) << name;
  }
  EXPECT_EQ(find_profile("roomba"), nullptr);
  // The published top speeds (assets/README.md).
  EXPECT_NEAR(max_speed(*find_profile("turtlebot3_burger")), 0.22, 1e-12);
  EXPECT_NEAR(max_speed(jackal()), 2.0, 1e-12);
  EXPECT_NEAR(max_speed(*find_profile("husky")), 1.0, 1e-12);
}

TEST(DriveCommand, IdealPassesAnyCommand) {
  const Command wanted{-10.56, 7.0};
  const DriveCommand d = drive_command(*find_profile("ideal"), {0.4, 0.0}, wanted, 0.01);
  EXPECT_EQ(d.cmd.u, wanted.u);
  EXPECT_EQ(d.cmd.omega, wanted.omega);
  EXPECT_FALSE(d.speed_bound || d.accel_bound);
}

TEST(DriveCommand, WheelSaturationKeepsTheCurvature) {
  RobotProfile p = jackal();
  p.max_linear_acceleration = p.max_angular_acceleration = 1e9;  // speed limits alone
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-12, 12), w(-20, 20);
  for (int k = 0; k < 200; ++k) {
    const Command wanted{u(rng), w(rng)};
    const DriveCommand d = drive_command(p, {}, wanted, 0.01);
    const double half = 0.5 * p.track_width;
    const double left = (d.cmd.u - half * d.cmd.omega) / p.wheel_radius;
    const double right = (d.cmd.u + half * d.cmd.omega) / p.wheel_radius;
    EXPECT_LE(std::max(std::abs(left), std::abs(right)), p.max_wheel_speed * (1 + 1e-12));
    // Same direction in (u, omega): the same arc, only slower.
    EXPECT_NEAR(d.cmd.u * wanted.omega - d.cmd.omega * wanted.u, 0.0, 1e-9);
    EXPECT_GE(d.cmd.u * wanted.u, 0.0);
    const double wl = (wanted.u - half * wanted.omega) / p.wheel_radius;
    const double wr = (wanted.u + half * wanted.omega) / p.wheel_radius;
    EXPECT_EQ(d.speed_bound, std::max(std::abs(wl), std::abs(wr)) > p.max_wheel_speed);
  }
}

TEST(DriveCommand, PaperBackingSpeedIsCutToWhatTheRobotCanDo) {
  // The paper's u_av = -k_i = -10.56 m/s from a coverage speed of 0.4 m/s.
  const RobotProfile& p = jackal();
  Command c{0.4, 0.0};
  double t = 0.0;
  while (c.u > -max_speed(p) + 1e-9 && t < 10.0) {
    const DriveCommand d = drive_command(p, c, {-10.56, 0.0}, 0.01);
    EXPECT_LE(std::abs(d.cmd.u - c.u), p.max_linear_acceleration * 0.01 * (1 + 1e-12));
    EXPECT_TRUE(d.accel_bound || d.speed_bound);
    c = d.cmd;
    t += 0.01;
  }
  EXPECT_NEAR(c.u, -max_speed(p), 1e-9);
  // 2.4 m/s of change at 20 m/s^2 takes 0.12 s.
  EXPECT_NEAR(t, 0.12, 0.011);
}

TEST(DriveCommand, AccelerationCutKeepsTheDirectionOfTheChange) {
  const RobotProfile& p = *find_profile("husky");
  const Command prev{0.2, 0.1};
  const Command wanted{0.5, -1.0};  // within the wheels' speeds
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
