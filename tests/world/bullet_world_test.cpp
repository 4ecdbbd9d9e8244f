// The Bullet world: unicycle motion against the exact solution, stopping at obstacles and
// walls, rear ray casts against analytic ray-circle distances, contacts, determinism.
#include "covsim/world/bullet_world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "covsim/core/robot_profile.hpp"
#include "covsim/world/kinematic_world.hpp"

namespace covsim {
namespace {

constexpr double kRadius = 0.4;
constexpr double kHeight = 0.3;

// A 16-sided prism of circumradius 0.4 m and height 0.3 m standing on z = 0, a vertex on +x.
TriangleMesh prism_chassis() {
  constexpr int kSides = 16;
  TriangleMesh m;
  for (int k = 0; k < kSides; ++k) {
    const double a = 2.0 * kPi * k / kSides;
    const auto x = static_cast<float>(kRadius * std::cos(a));
    const auto y = static_cast<float>(kRadius * std::sin(a));
    m.vertices.emplace_back(x, y, 0.0f);
    m.vertices.emplace_back(x, y, static_cast<float>(kHeight));
  }
  const auto v = [](int k, int top) { return static_cast<std::uint32_t>(2 * (k % kSides) + top); };
  for (int k = 0; k < kSides; ++k) {
    // Side quad as two triangles; the caps as fans around vertex 0.
    m.indices.insert(m.indices.end(),
                     {v(k, 0), v(k + 1, 0), v(k + 1, 1), v(k, 0), v(k + 1, 1), v(k, 1)});
    if (k >= 1 && k + 1 < kSides) {
      m.indices.insert(m.indices.end(),
                       {v(0, 0), v(k + 1, 0), v(k, 0), v(0, 1), v(k, 1), v(k + 1, 1)});
    }
  }
  return m;
}

RobotBody prism_body() { return RobotBody{prism_chassis(), kRadius, 10.0, 0.5, std::nullopt}; }

BulletConfig free_config() { return BulletConfig{}; }

double heading_error(double a, double b) { return std::abs(wrap_angle(a - b)); }

// Distance along a unit ray to a circle, if it is hit within max_range.
std::optional<double> ray_circle(const Eigen::Vector2d& o, const Eigen::Vector2d& d,
                                 double max_range, const Eigen::Vector2d& c, double r) {
  const Eigen::Vector2d oc = o - c;
  const double b = oc.dot(d);
  const double disc = b * b - (oc.squaredNorm() - r * r);
  if (disc < 0.0 || b >= 0.0) return std::nullopt;
  const double s = -b - std::sqrt(disc);
  if (s > max_range) return std::nullopt;
  return s;
}

bool has_contact(const std::vector<Contact>& cs, HitKind ka, int a, HitKind kb, int b) {
  for (const Contact& c : cs) {
    if (c.kind_a == ka && c.a == a && c.kind_b == kb && c.b == b && c.depth > 0.0) return true;
  }
  return false;
}

// Free motion: with nothing to touch, the rigid bodies follow the exact unicycle. Measured
// (Bullet 3.24, float; substep_hz 240, so two 5 ms substeps per 10 ms step; robots at 0 and
// 60 m from the origin): over 60 s the position error stays below 0.4 mm and the heading
// error below 3e-5 rad, float rounding. Tolerances 2 mm and 2e-4 rad: a wrong sign, a lost
// substep (5 ms of travel lost every step), or the velocity set from the yaw at the start of
// each substep instead of mid-substep (7 mm here) all fail them.
TEST(BulletWorld, FreeMotionFollowsTheExactUnicycle) {
  const std::vector<Pose> start{{0.0, 0.0, 0.3}, {0.0, 60.0, -2.0}};
  BulletWorld bullet(start, prism_body(), {}, free_config());
  KinematicWorld exact(start, kRadius, {});
  const double dt = 0.01;
  double max_pos = 0.0;
  double max_heading = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * dt;
    const Command c0{0.5 + 0.3 * std::sin(0.2 * t), 0.4 * std::cos(0.13 * t)};
    const Command c1{0.8 - 0.3 * std::cos(0.3 * t), -0.5 * std::sin(0.17 * t) + 0.1};
    bullet.set_command(0, c0);
    exact.set_command(0, c0);
    bullet.set_command(1, c1);
    exact.set_command(1, c1);
    bullet.step(dt);
    exact.step(dt);
    ASSERT_TRUE(bullet.contacts().empty()) << "the robots were meant to stay apart, t = " << t;
    for (std::size_t i = 0; i < 2; ++i) {
      max_pos = std::max(max_pos, (bullet.pose(i).position() - exact.pose(i).position()).norm());
      max_heading = std::max(max_heading, heading_error(bullet.pose(i).theta, exact.pose(i).theta));
    }
  }
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT((bullet.pose(i).position() - exact.pose(i).position()).norm(), 2e-3) << "robot " << i;
    EXPECT_LT(heading_error(bullet.pose(i).theta, exact.pose(i).theta), 2e-4) << "robot " << i;
  }
  EXPECT_LT(max_pos, 2e-3);
  EXPECT_LT(max_heading, 2e-4);
  RecordProperty("max_position_error_m", std::to_string(max_pos));
  RecordProperty("max_heading_error_rad", std::to_string(max_heading));
}

TEST(BulletWorld, VelocityIsTheStepsDisplacementOverDt) {
  BulletWorld w({{1.0, -2.0, 0.5}}, prism_body(), {}, free_config());
  w.set_command(0, {0.7, 0.0});
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector2d before = w.pose(0).position();
    w.step(0.01);
    const Eigen::Vector2d v = w.velocity(0);
    EXPECT_NEAR(v.x(), 0.7 * std::cos(0.5), 1e-4);
    EXPECT_NEAR(v.y(), 0.7 * std::sin(0.5), 1e-4);
    EXPECT_NEAR((w.pose(0).position() - before).norm(), 0.007, 1e-6);
    EXPECT_NEAR(w.pose(0).theta, 0.5, 1e-6);
  }
  w.set_command(0, {0.0, 0.0});
  w.step(0.01);
  EXPECT_EQ(w.velocity(0), Eigen::Vector2d::Zero());
}

// Driven straight at a cylinder, the robot stops against it and reports the contact. It rests
// at the contact solver's slop (2 mm) of penetration; a prism's vertex pressed on a round
// surface is an unstable balance, so over the 2 s of pushing it turns by about 1e-3 rad.
TEST(BulletWorld, RobotStopsAgainstACylinderAndReportsTheContact) {
  const Obstacle cyl{{3.0, 0.0}, 0.5, 1.0};
  BulletWorld w({{0.0, 0.0, 0.0}}, prism_body(), {cyl}, free_config());
  w.set_command(0, {1.0, 0.0});
  const double reach = cyl.radius + kRadius;
  double closest = 1e9;
  int steps_pushing = 0;
  int steps_in_contact = 0;
  for (int k = 0; k < 400; ++k) {
    w.step(0.01);
    const double d = (w.pose(0).position() - cyl.centre).norm();
    closest = std::min(closest, d);
    if (d < reach - 1e-3) {  // pressed in
      ++steps_pushing;
      if (has_contact(w.contacts(), HitKind::robot, 0, HitKind::obstacle, 0)) ++steps_in_contact;
    }
  }
  EXPECT_GE(closest, reach - 0.05);
  EXPECT_GE(closest, reach - 0.005);
  EXPECT_NEAR((w.pose(0).position() - cyl.centre).norm(), reach, 0.005);
  EXPECT_NEAR(w.pose(0).y, 0.0, 0.005);
  EXPECT_NEAR(w.pose(0).theta, 0.0, 0.01);
  EXPECT_GT(steps_pushing, 150);
  EXPECT_EQ(steps_in_contact, steps_pushing) << "a pushing robot reports its contact at every step";
  const std::vector<Contact> cs = w.contacts();
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_GT(cs[0].depth, 0.0);
  EXPECT_LT(cs[0].depth, 0.005);
  EXPECT_LT(w.velocity(0).norm(), 0.01) << "it pushes, it does not move";

  // Backing away clears the contact.
  w.set_command(0, {-1.0, 0.0});
  for (int k = 0; k < 20; ++k) w.step(0.01);
  EXPECT_TRUE(w.contacts().empty());
}

// The rear fan: rays at bearings pi - alpha .. pi + alpha from a robot's centre, a cylinder
// behind it.
TEST(BulletWorld, RearRaysMatchAnalyticRayCircleDistances) {
  const Pose caster{1.0, 2.0, 0.3};
  const Eigen::Vector2d back(-std::cos(caster.theta), -std::sin(caster.theta));
  const Eigen::Vector2d left(-std::sin(caster.theta), std::cos(caster.theta));
  const Obstacle cyl{caster.position() + 2.0 * back + 0.2 * left, 0.5, 1.0};
  BulletWorld w({caster}, prism_body(), {cyl}, free_config());

  const double alpha = 0.6;
  const double max_range = 4.0;
  std::vector<Ray> rays;
  for (int k = 0; k <= 24; ++k) {
    const double bearing = kPi - alpha + 2.0 * alpha * k / 24.0;
    const double a = caster.theta + bearing;
    rays.push_back({caster.position(), {std::cos(a), std::sin(a)}, max_range, 0});
  }
  std::vector<RayHit> hits;
  w.cast_rays(rays, hits);
  ASSERT_EQ(hits.size(), rays.size());
  int n_hit = 0;
  int n_miss = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const std::optional<double> expected =
        ray_circle(rays[k].origin, rays[k].direction, max_range, cyl.centre, cyl.radius);
    ASSERT_EQ(hits[k].range.has_value(), expected.has_value()) << "ray " << k;
    if (expected) {
      ++n_hit;
      // Asked: within 1e-3 m. The intersection is exact (Bullet's own rayTest is off by 1-2 mm).
      EXPECT_NEAR(*hits[k].range, *expected, 1e-9) << "ray " << k;
      EXPECT_EQ(hits[k].kind, HitKind::obstacle);
      EXPECT_EQ(hits[k].id, 0);
    } else {
      ++n_miss;
      EXPECT_EQ(hits[k].kind, HitKind::none);
      EXPECT_EQ(hits[k].id, -1);
    }
  }
  EXPECT_GT(n_hit, 5);
  EXPECT_GT(n_miss, 5);

  // Out of range: the same central ray, shorter than the distance, reports nothing.
  const Ray central{caster.position(), back, 1.0, 0};
  w.cast_rays({central}, hits);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_FALSE(hits[0].range.has_value());
}

TEST(BulletWorld, RaysSkipTheIgnoredRobotAndNameTheRobotTheyHit) {
  // Robot 1 stands between robot 0 and the cylinder, on the line of the rays; both prisms
  // have a vertex on the x axis, at 0.4 m from their centres.
  const Obstacle cyl{{6.0, 0.0}, 0.5, 1.0};
  BulletWorld w({{0.0, 0.0, 0.0}, {3.0, 0.0, 0.0}}, prism_body(), {cyl}, free_config());
  const Eigen::Vector2d o = Eigen::Vector2d::Zero();
  const Eigen::Vector2d x = Eigen::Vector2d::UnitX();
  std::vector<RayHit> hits;
  w.cast_rays({{o, x, 10.0, 0},
               {o, x, 10.0, 1},
               {o, -x, 10.0, 0},
               {o, x, 2.0, 0},
               {{1.0, 0.0}, x, 10.0, 1},
               {{1.0, 0.0}, x, 10.0, -1}},
              hits);
  ASSERT_EQ(hits.size(), 6u);
  // From robot 0's centre, ignoring itself: robot 1's hull.
  ASSERT_TRUE(hits[0].range.has_value());
  EXPECT_EQ(hits[0].kind, HitKind::robot);
  EXPECT_EQ(hits[0].id, 1);
  EXPECT_NEAR(*hits[0].range, 3.0 - kRadius, 1e-3);
  // The same ray not ignoring robot 0 starts inside it: range 0, as in KinematicWorld.
  ASSERT_TRUE(hits[1].range.has_value());
  EXPECT_EQ(hits[1].kind, HitKind::robot);
  EXPECT_EQ(hits[1].id, 0);
  EXPECT_EQ(*hits[1].range, 0.0);
  // Nothing behind robot 0; nothing within 2 m ahead of it.
  EXPECT_FALSE(hits[2].range.has_value());
  EXPECT_EQ(hits[2].kind, HitKind::none);
  EXPECT_FALSE(hits[3].range.has_value());
  // From outside both robots: ignoring robot 1 reaches the cylinder at 6 - 0.5 - 1; not
  // ignoring it meets robot 1.
  ASSERT_TRUE(hits[4].range.has_value());
  EXPECT_EQ(hits[4].kind, HitKind::obstacle);
  EXPECT_EQ(hits[4].id, 0);
  EXPECT_NEAR(*hits[4].range, 4.5, 1e-9);
  ASSERT_TRUE(hits[5].range.has_value());
  EXPECT_EQ(hits[5].kind, HitKind::robot);
  EXPECT_EQ(hits[5].id, 1);
  EXPECT_NEAR(*hits[5].range, 2.0 - kRadius, 1e-3);
}

// A ray meets a robot on its hull: at a vertex 0.4 m out, on a face at the prism's apothem
// (the collision margin puts the face 0.2 mm further out).
TEST(BulletWorld, RaysMeetTheRobotsHullAtVerticesAndFaces) {
  BulletWorld w({{0.0, 0.0, 0.0}, {3.0, 0.0, 0.0}, {0.0, 3.0, kPi / 16}}, prism_body(), {},
                free_config());
  std::vector<RayHit> hits;
  w.cast_rays({{{0.0, 0.0}, {1.0, 0.0}, 5.0, 0}, {{0.0, 0.0}, {0.0, 1.0}, 5.0, 0}}, hits);
  ASSERT_TRUE(hits[0].range && hits[1].range);
  EXPECT_EQ(hits[0].id, 1);
  EXPECT_EQ(hits[1].id, 2);
  EXPECT_NEAR(*hits[0].range, 3.0 - kRadius, 1e-3);
  // Robot 2, turned by pi/16, has vertices at 23 pi/16 and 25 pi/16: the face between them
  // faces -y, towards the ray.
  EXPECT_NEAR(*hits[1].range, 3.0 - kRadius * std::cos(kPi / 16), 1e-3);
}

TEST(BulletWorld, WallsKeepRobotsInsideTheDomain) {
  BulletConfig config;
  config.walls = true;
  config.domain = Domain{0.0, 0.0, 10.0, 8.0};
  // One robot at each wall: +x, -y, and a diagonal into the (0, 8) corner.
  BulletWorld w({{5.0, 4.0, 0.0}, {2.0, 3.0, -kPi / 2}, {2.0, 6.0, 3.0 * kPi / 4}}, prism_body(),
                {}, config);
  for (std::size_t i = 0; i < 3; ++i) w.set_command(i, {1.5, 0.0});
  const Domain inner{config.domain.xmin + kRadius - 0.05, config.domain.ymin + kRadius - 0.05,
                     config.domain.xmax - kRadius + 0.05, config.domain.ymax - kRadius + 0.05};
  for (int k = 0; k < 600; ++k) {
    w.step(0.01);
    for (std::size_t i = 0; i < 3; ++i)
      ASSERT_TRUE(inner.contains(w.pose(i).position())) << "robot " << i << " step " << k;
  }
  EXPECT_NEAR(w.pose(0).x, 10.0 - kRadius, 0.01);
  EXPECT_NEAR(w.pose(1).y, kRadius, 0.01);
  const std::vector<Contact> cs = w.contacts();
  EXPECT_TRUE(has_contact(cs, HitKind::robot, 0, HitKind::wall, 1));
  EXPECT_TRUE(has_contact(cs, HitKind::robot, 1, HitKind::wall, 2));
  EXPECT_TRUE(has_contact(cs, HitKind::robot, 2, HitKind::wall, 0) ||
              has_contact(cs, HitKind::robot, 2, HitKind::wall, 3));

  // A ray at the boundary names the wall.
  std::vector<RayHit> hits;
  w.cast_rays({{{5.0, 4.0}, {0.0, 1.0}, 10.0, -1}}, hits);
  ASSERT_TRUE(hits[0].range.has_value());
  EXPECT_EQ(hits[0].kind, HitKind::wall);
  EXPECT_EQ(hits[0].id, 3);
  EXPECT_NEAR(*hits[0].range, 4.0, 1e-3);
}

// Robots pushing into each other: contacts are robot-robot, the lower id first, in order.
TEST(BulletWorld, RobotContactsAreOrderedPairs) {
  BulletWorld w({{0.0, 0.0, 0.0}, {2.0, 0.0, kPi}, {10.0, 0.0, kPi}, {8.0, 0.0, 0.0}}, prism_body(),
                {}, free_config());
  for (std::size_t i = 0; i < 4; ++i) w.set_command(i, {1.0, 0.0});
  for (int k = 0; k < 200; ++k) w.step(0.01);
  const std::vector<Contact> cs = w.contacts();
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_TRUE(has_contact(cs, HitKind::robot, 0, HitKind::robot, 1));
  EXPECT_TRUE(has_contact(cs, HitKind::robot, 2, HitKind::robot, 3));
  EXPECT_EQ(cs[0].a, 0);
  EXPECT_EQ(cs[1].a, 2);
  EXPECT_NEAR((w.pose(0).position() - w.pose(1).position()).norm(), 2.0 * kRadius, 0.01);
}

// Same calls, same bits: two worlds with pushing robots, obstacles and walls, one of them
// observed (contacts, rays) and one not.
TEST(BulletWorld, IdenticalWorldsGiveBitIdenticalPoses) {
  const std::vector<Pose> start{
      {0.0, 0.0, 0.0}, {2.0, 0.1, kPi}, {1.0, 2.0, -1.0}, {4.0, 3.0, 2.5}, {-2.0, 1.0, 0.2}};
  const std::vector<Obstacle> obstacles{{{1.0, 4.0}, 0.6, 1.0}, {{3.0, -1.5}, 0.4, 1.0}};
  BulletConfig config;
  config.walls = true;
  config.domain = Domain{-4.0, -4.0, 6.0, 6.0};
  BulletWorld a(start, prism_body(), obstacles, config);
  BulletWorld b(start, prism_body(), obstacles, config);
  int contact_steps = 0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 0.01;
    for (std::size_t i = 0; i < start.size(); ++i) {
      const Command c{0.8 + 0.2 * std::sin(t + static_cast<double>(i)),
                      0.6 * std::cos(0.5 * t * static_cast<double>(i + 1))};
      a.set_command(i, c);
      b.set_command(i, c);
    }
    a.step(0.01);
    b.step(0.01);
    // Only world a is observed: contacts and rays must not disturb the simulation.
    if (!a.contacts().empty()) ++contact_steps;
    std::vector<RayHit> hits;
    a.cast_rays({{a.pose(0).position(), {1.0, 0.0}, 3.0, 0}}, hits);
  }
  EXPECT_GT(contact_steps, 0) << "the scene is meant to exercise the contact solver";
  for (std::size_t i = 0; i < start.size(); ++i) {
    EXPECT_EQ(a.pose(i).x, b.pose(i).x);
    EXPECT_EQ(a.pose(i).y, b.pose(i).y);
    EXPECT_EQ(a.pose(i).theta, b.pose(i).theta);
  }
}

TEST(BulletWorld, RejectsBadBodies) {
  RobotBody flat = prism_body();
  flat.chassis.vertices.clear();
  EXPECT_THROW(BulletWorld({{0.0, 0.0, 0.0}}, flat, {}, free_config()), std::invalid_argument);
  RobotBody massless = prism_body();
  massless.mass = 0.0;
  EXPECT_THROW(BulletWorld({{0.0, 0.0, 0.0}}, massless, {}, free_config()), std::invalid_argument);
}

// A driven chassis: the jackal profile (17 kg, 2 m/s^2 speeding up and 4 m/s^2 braking,
// 4 rad/s^2, traction 0.8) with its motors sized for the larger, as the simulation does, or
// for `motor_acceleration` where given.
RobotBody driven_body(std::optional<double> motor_acceleration = std::nullopt) {
  const RobotProfile& p = *find_profile("jackal");
  RobotBody b{prism_chassis(), p.body_radius, p.mass, 0.5, std::nullopt};
  RobotDrive d;
  d.max_linear_acceleration =
      motor_acceleration.value_or(std::max(p.max_linear_acceleration, p.max_linear_deceleration));
  d.max_angular_acceleration = p.max_angular_acceleration;
  d.traction = p.traction;
  b.drive = d;
  return b;
}

// Free of contacts, the driven chassis and the kinematic world agree when both are given
// the profile's limited command: the motors' peak force reaches each step's command within
// a substep or two. Measured: 1.1 cm apart after 20 s of commands that ask for more than the
// robot can do (the limits bind all along; each acceleration step lags by a third of a
// substep). Tolerance 3 cm: a drive that ignored its peak force or a command reached a step
// late (1 m per 20 s here) fails it.
TEST(BulletWorld, DrivenChassisFollowsTheLimitedCommandLikeTheKinematicWorld) {
  const RobotProfile& p = *find_profile("jackal");
  const std::vector<Pose> start{{0.0, 0.0, 0.3}, {0.0, 30.0, -2.0}};
  BulletWorld bullet(start, driven_body(), {}, free_config());
  KinematicWorld exact(start, p.body_radius, {});
  const double dt = 0.01;
  Command applied[2];
  double max_pos = 0.0;
  int binds = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    const Command wanted[2] = {{3.0 * std::sin(0.7 * t), 4.0 * std::cos(0.5 * t)},
                               {k % 300 < 150 ? 2.5 : -2.5, 0.3}};
    for (std::size_t i = 0; i < 2; ++i) {
      const DriveCommand d = drive_command(p, applied[i], wanted[i], dt);
      binds += d.speed_bound || d.accel_bound ? 1 : 0;
      applied[i] = d.cmd;
      bullet.set_command(i, d.cmd);
      exact.set_command(i, d.cmd);
    }
    bullet.step(dt);
    exact.step(dt);
    for (std::size_t i = 0; i < 2; ++i)
      max_pos = std::max(max_pos, (bullet.pose(i).position() - exact.pose(i).position()).norm());
  }
  EXPECT_GT(binds, 500);
  EXPECT_LT(max_pos, 0.03);
  RecordProperty("max_position_error_m", std::to_string(max_pos));
}

// A driven robot commanded to stand still resists a push through its motors: head on, the
// pusher's peak force meets the same peak force, so after the impact (which shares the
// pusher's momentum) the pair drifts at a constant speed instead of accelerating to the
// pusher's command. Pushed from the side it is held by its tyres' traction, mu m g = 133 N.
// Motors weaker than that (2 m a_max = 34 N at 1 m/s^2) stop the pair after the impact; the
// jackal's, sized for its braking (2 m x 4 m/s^2 = 136 N), push no harder than their own
// tyres grip, 133 N again, so the pair drifts on at the impact's share of the speed, no
// faster: one robot cannot shove another of its kind.
TEST(BulletWorld, ADrivenRobotResistsAPush) {
  const double gap0 = 0.75;
  BulletWorld head_on({{0.0, 0.0, 0.0}, {gap0, 0.0, kPi}}, driven_body(), {}, free_config());
  BulletWorld side({{0.0, 0.0, 0.0}, {gap0, 0.0, kPi / 2}}, driven_body(), {}, free_config());
  BulletWorld weak({{0.0, 0.0, 0.0}, {gap0, 0.0, kPi / 2}}, driven_body(1.0), {}, free_config());
  for (int k = 0; k < 300; ++k) {
    for (BulletWorld* w : {&head_on, &side, &weak}) {
      w->set_command(0, {1.0, 0.0});
      w->set_command(1, {0.0, 0.0});
      w->step(0.01);
    }
  }
  // Free, robot 0 would have travelled 3 m in these 3 s.
  EXPECT_LT(head_on.pose(0).x, 2.0);
  EXPECT_LT(head_on.velocity(0).x(), 0.6);  // half the command: the impact's share, no more
  EXPECT_FALSE(head_on.contacts().empty());
  const double held = weak.pose(1).x - gap0;
  RecordProperty("side_push_weak_motors_m", std::to_string(held));
  RecordProperty("side_push_drift_m_s", std::to_string(side.velocity(1).x()));
  EXPECT_LT(held, 0.1);
  EXPECT_GT(side.velocity(1).x(), 0.3);
  EXPECT_LT(side.velocity(1).x(), 0.6);
  EXPECT_LT(side.pose(0).x, 2.0);
}

}  // namespace
}  // namespace covsim
