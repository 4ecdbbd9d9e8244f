// The kinematic world: exact unicycle steps, velocities, ray casts against discs, contacts.
#include "covsim/world/kinematic_world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace covsim {
namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

TEST(KinematicWorld, StepMovesRobotsAndVelocityIsDisplacementOverDt) {
  KinematicWorld w({{0, 0, 0}, {5, 5, kPi / 2.0}, {-3, 2, 1.0}}, 0.3, {});
  ASSERT_EQ(w.robot_count(), 3u);
  EXPECT_EQ(w.velocity(0), Eigen::Vector2d::Zero());
  const Command cmds[3] = {{1.0, 0.0}, {0.5, 0.8}, {0.0, 1.0}};
  for (std::size_t i = 0; i < 3; ++i) w.set_command(i, cmds[i]);
  const double dt = 0.1;
  for (int k = 0; k < 5; ++k) {
    Pose before[3];
    for (std::size_t i = 0; i < 3; ++i) before[i] = w.pose(i);
    w.step(dt);
    for (std::size_t i = 0; i < 3; ++i) {
      const Pose expect = integrate_unicycle(before[i], cmds[i], dt);
      EXPECT_NEAR(w.pose(i).x, expect.x, 1e-12);
      EXPECT_NEAR(w.pose(i).y, expect.y, 1e-12);
      EXPECT_NEAR(w.pose(i).theta, expect.theta, 1e-12);
      const Eigen::Vector2d v = (w.pose(i).position() - before[i].position()) / dt;
      EXPECT_NEAR((w.velocity(i) - v).norm(), 0.0, 1e-12);
    }
  }
  EXPECT_NEAR(w.pose(0).x, 0.5, 1e-12);
  EXPECT_NEAR(w.velocity(0).x(), 1.0, 1e-12);
  EXPECT_NEAR(w.velocity(0).y(), 0.0, 1e-12);
  EXPECT_GT(w.velocity(1).norm(), 0.49);  // a chord of an arc: slightly under u
  EXPECT_LT(w.velocity(1).norm(), 0.5);
  EXPECT_EQ(w.velocity(2), Eigen::Vector2d::Zero());  // turning in place
  EXPECT_NEAR(w.pose(2).theta, 1.5, 1e-12);
}

Ray make_ray(Eigen::Vector2d o, double angle, double range, int ignore) {
  Ray r;
  r.origin = o;
  r.direction = {std::cos(angle), std::sin(angle)};
  r.max_range = range;
  r.ignore_robot = ignore;
  return r;
}

// Robots at (0,0), (5,0), (0,5) of radius 0.5; obstacle at (-4,0) of radius 1.
KinematicWorld ray_world() {
  return KinematicWorld({{0, 0, 0}, {5, 0, 0}, {0, 5, 0}}, 0.5,
                        {{Eigen::Vector2d(-4, 0), 1.0, 1.0}});
}

TEST(KinematicWorldRays, AnalyticRanges) {
  const KinematicWorld w = ray_world();
  std::vector<Ray> rays = {
      make_ray({0, 0}, 0.0, 6.0, 0),         // robot 1 head-on: 4.5
      make_ray({0, 0.3}, 0.0, 6.0, 0),       // robot 1 off-centre: 5 - sqrt(0.25 - 0.09) = 4.6
      make_ray({0, 0}, kPi, 6.0, 0),         // obstacle: 3
      make_ray({0, 0}, kPi / 2.0, 6.0, 0),   // robot 2: 4.5
      make_ray({0, 0}, kPi / 2.0, 4.0, 0),   // robot 2 beyond range
      make_ray({0, 0}, -kPi / 2.0, 6.0, 0),  // nothing
      make_ray({-10, 0}, 0.0, 20.0, -1),     // obstacle first (5), not robot 0 behind it
      make_ray({0, 0}, 0.0, 6.0, -1),        // not ignoring itself: starts inside robot 0
      make_ray({-4.2, 0.1}, 0.0, 6.0, -1),   // starts inside the obstacle
      make_ray({0, 0}, kPi / 4.0, 6.0, 0),   // between robots 1 and 2: nothing
  };
  std::vector<RayHit> hits;
  w.cast_rays(rays, hits);
  ASSERT_EQ(hits.size(), rays.size());
  auto expect_hit = [&](std::size_t k, double range, HitKind kind, int id) {
    ASSERT_TRUE(hits[k].range.has_value()) << "ray " << k;
    EXPECT_NEAR(*hits[k].range, range, 1e-12) << "ray " << k;
    EXPECT_EQ(hits[k].kind, kind) << "ray " << k;
    EXPECT_EQ(hits[k].id, id) << "ray " << k;
  };
  auto expect_none = [&](std::size_t k) {
    EXPECT_FALSE(hits[k].range.has_value()) << "ray " << k;
    EXPECT_EQ(hits[k].kind, HitKind::none) << "ray " << k;
  };
  expect_hit(0, 4.5, HitKind::robot, 1);
  expect_hit(1, 5.0 - std::sqrt(0.25 - 0.09), HitKind::robot, 1);
  expect_hit(2, 3.0, HitKind::obstacle, 0);
  expect_hit(3, 4.5, HitKind::robot, 2);
  expect_none(4);
  expect_none(5);
  expect_hit(6, 5.0, HitKind::obstacle, 0);
  expect_hit(7, 0.0, HitKind::robot, 0);
  expect_hit(8, 0.0, HitKind::obstacle, 0);
  expect_none(9);
}

TEST(KinematicWorldRays, IgnoreRobotSeesThroughItself) {
  const KinematicWorld w = ray_world();
  std::vector<RayHit> hits;
  // From robot 1's centre towards robot 0: ignoring 1 it hits 0 at 4.5; ignoring 0 it starts
  // inside 1 (range 0).
  w.cast_rays({make_ray({5, 0}, kPi, 6.0, 1), make_ray({5, 0}, kPi, 6.0, 0)}, hits);
  ASSERT_TRUE(hits[0].range);
  EXPECT_NEAR(*hits[0].range, 4.5, 1e-12);
  EXPECT_EQ(hits[0].id, 0);
  ASSERT_TRUE(hits[1].range);
  EXPECT_EQ(*hits[1].range, 0.0);
  EXPECT_EQ(hits[1].id, 1);
}

// Independent reference: march along the ray until a point lies inside a circle.
std::optional<double> march(const Ray& r,
                            const std::vector<std::pair<Eigen::Vector2d, double>>& circles,
                            double step) {
  for (double s = 0.0; s <= r.max_range; s += step) {
    const Eigen::Vector2d p = r.origin + s * r.direction;
    for (const auto& [c, rad] : circles)
      if ((p - c).norm() <= rad) return s;
  }
  return std::nullopt;
}

TEST(KinematicWorldRays, RandomRaysAgainstMarching) {
  const std::vector<Pose> poses = {{0, 0, 0}, {3, 1, 0}, {-2, 3, 0}, {1, -4, 0}};
  const std::vector<Obstacle> obs = {{Eigen::Vector2d(-3, -2), 1.0, 1.0},
                                     {Eigen::Vector2d(4, -2), 0.7, 1.0}};
  const double body = 0.4;
  const KinematicWorld w(poses, body, obs);
  std::mt19937 rng(5);
  std::vector<Eigen::Vector2d> targets;
  for (const Pose& p : poses) targets.push_back(p.position());
  for (const Obstacle& o : obs) targets.push_back(o.centre);
  std::vector<Ray> rays;
  for (int k = 0; k < 150; ++k) {
    // From a robot's centre, roughly towards some other circle, so that many rays hit,
    // some graze and some miss.
    const std::size_t self = rng() % poses.size();
    std::size_t target = rng() % targets.size();
    if (target == self) target = (target + 1) % targets.size();
    const Eigen::Vector2d o = poses[self].position();
    const Eigen::Vector2d to = targets[target] - o;
    const double angle = std::atan2(to.y(), to.x()) + uniform(rng, -0.3, 0.3);
    rays.push_back(make_ray(o, angle, uniform(rng, 3.0, 9.0), static_cast<int>(self)));
  }
  std::vector<RayHit> hits;
  w.cast_rays(rays, hits);
  int hit_count = 0, miss_count = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    std::vector<std::pair<Eigen::Vector2d, double>> circles;
    for (std::size_t j = 0; j < poses.size(); ++j)
      if (static_cast<int>(j) != rays[k].ignore_robot)
        circles.emplace_back(poses[j].position(), body);
    for (const Obstacle& o : obs) circles.emplace_back(o.centre, o.radius);
    const std::optional<double> ref = march(rays[k], circles, 1e-3);
    if (!ref) {
      ++miss_count;
      // A hit the march missed can only be a graze or one right at max range.
      if (hits[k].range) {
        const Eigen::Vector2d p = rays[k].origin + *hits[k].range * rays[k].direction;
        double inside = std::numeric_limits<double>::infinity();
        for (const auto& [c, rad] : circles) inside = std::min(inside, (p - c).norm() - rad);
        EXPECT_NEAR(inside, 0.0, 1e-9) << "ray " << k << ": reported point is not on a circle";
      }
      continue;
    }
    if (*ref > rays[k].max_range - 2e-3) continue;  // at the range limit: either answer is fine
    ++hit_count;
    ASSERT_TRUE(hits[k].range.has_value()) << "ray " << k;
    EXPECT_NEAR(*hits[k].range, *ref, 1.1e-3) << "ray " << k;
  }
  EXPECT_GT(hit_count, 40);  // the sample exercised hits and misses
  EXPECT_GT(miss_count, 10);
}

TEST(KinematicWorldContacts, DepthsForRobotPairsAndObstacles) {
  // Robots of radius 0.5: 0 and 1 overlap by 0.2, 2 is clear of everything; robot 3 overlaps
  // the obstacle (radius 1 at (10, 0)) by 0.3.
  const KinematicWorld w({{0, 0, 0}, {0.8, 0, 0}, {0, 5, 0}, {8.8, 0, 0}}, 0.5,
                         {{Eigen::Vector2d(10, 0), 1.0, 1.0}});
  const std::vector<Contact> cs = w.contacts();
  ASSERT_EQ(cs.size(), 2u);
  bool saw_pair = false, saw_obstacle = false;
  for (const Contact& c : cs) {
    if (c.kind_b == HitKind::robot) {
      saw_pair = true;
      EXPECT_EQ(c.kind_a, HitKind::robot);
      EXPECT_EQ(std::min(c.a, c.b), 0);
      EXPECT_EQ(std::max(c.a, c.b), 1);
      EXPECT_NEAR(c.depth, 0.2, 1e-12);
    } else {
      saw_obstacle = true;
      EXPECT_EQ(c.kind_a, HitKind::robot);
      EXPECT_EQ(c.a, 3);
      EXPECT_EQ(c.kind_b, HitKind::obstacle);
      EXPECT_EQ(c.b, 0);
      EXPECT_NEAR(c.depth, 0.3, 1e-12);
    }
  }
  EXPECT_TRUE(saw_pair);
  EXPECT_TRUE(saw_obstacle);
}

TEST(KinematicWorldContacts, NoneWhenApartAndAfterSeparating) {
  KinematicWorld w({{0, 0, 0}, {1.5, 0, kPi}}, 0.5, {{Eigen::Vector2d(0, 3), 1.0, 1.0}});
  EXPECT_TRUE(w.contacts().empty());
  // Drive them into each other: 1.5 apart, closing at 2 m/s for 0.5 s -> 0.5 apart, depth 0.5.
  w.set_command(0, {1.0, 0.0});
  w.set_command(1, {1.0, 0.0});
  w.step(0.5);
  const std::vector<Contact> cs = w.contacts();
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_NEAR(cs[0].depth, 0.5, 1e-12);
}

}  // namespace
// The arena's walls, as the Bullet world numbers them: rays meet the boundary line they leave
// D through, nearer things first, and a robot driven at a wall stops a body radius inside.
TEST(KinematicWorldArena, RaysMeetTheWallsAndARobotStopsAtOne) {
  const Domain d{-10, -10, 10, 10};
  KinematicWorld w({{0, 0, 0}, {8, 8, 0}}, 0.5, {{Eigen::Vector2d(-4, 0), 1.0, 1.0}}, d);
  std::vector<Ray> rays = {
      make_ray({0, 0}, kPi / 2.0, 20.0, 0),   // wall 3 at 10
      make_ray({0, 0}, -kPi / 2.0, 20.0, 0),  // wall 2 at 10
      make_ray({0, 0}, kPi, 20.0, 0),         // the obstacle (3) before wall 0
      make_ray({0, 0}, -kPi / 4.0, 20.0, 0),  // the corner: 10 sqrt 2
      make_ray({0, 0}, -kPi / 2.0, 5.0, 0),   // beyond range: nothing
  };
  std::vector<RayHit> hits;
  w.cast_rays(rays, hits);
  ASSERT_TRUE(hits[0].range && hits[1].range && hits[2].range && hits[3].range);
  EXPECT_NEAR(*hits[0].range, 10.0, 1e-12);
  EXPECT_EQ(hits[0].kind, HitKind::wall);
  EXPECT_EQ(hits[0].id, 3);
  EXPECT_EQ(hits[1].id, 2);
  EXPECT_EQ(hits[2].kind, HitKind::obstacle);
  EXPECT_NEAR(*hits[3].range, 10.0 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(hits[3].kind, HitKind::wall);
  EXPECT_FALSE(hits[4].range.has_value());

  w.set_command(1, {3.0, 0.0});  // from x = 8 towards wall 1 at x = 10
  w.step(1.0);
  EXPECT_DOUBLE_EQ(w.pose(1).x, 9.5);
  EXPECT_DOUBLE_EQ(w.velocity(1).x(), 1.5);
  const std::vector<Contact> c = w.contacts();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind_b, HitKind::wall);
  EXPECT_EQ(c[0].b, 1);
  EXPECT_DOUBLE_EQ(c[0].depth, 1.5);
  w.set_command(1, {0.0, 0.0});
  w.step(1.0);
  EXPECT_TRUE(w.contacts().empty());  // resting against it, no longer pressing
}

}  // namespace covsim
