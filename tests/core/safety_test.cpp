// The barrier-certificate speed filter (mode: safe), and why the project has it: the paper's
// switching strategy guards only neighbours inside the forward cone.
#include "core/safety.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "core/strategy.hpp"
#include "world/kinematic_world.hpp"

namespace covsim {
namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

Neighbour robot_at(Eigen::Vector2d p, Eigen::Vector2d v = Eigen::Vector2d::Zero(), int id = 0) {
  Neighbour n;
  n.position = p;
  n.velocity = v;
  n.id = id;
  return n;
}

Neighbour obstacle_at(Eigen::Vector2d p, double radius) {
  Neighbour n;
  n.position = p;
  n.radius = radius;
  n.is_obstacle = true;
  return n;
}

const SafetyParams kSp{3.0, 0.05, 2.0};

TEST(Safety, NoNeighboursLeavesTheCommandUnchanged) {
  const Command c{1.7, -0.4};
  const SafetyResult r = safety_filter(kSp, {1, 2, 0.3}, c, {});
  EXPECT_FALSE(r.modified);
  EXPECT_EQ(r.cmd.u, c.u);
  EXPECT_EQ(r.cmd.omega, c.omega);
}

TEST(Safety, MovingAwayFromACloseNeighbourIsNotModified) {
  const Pose q{0.0, 0.0, 0.0};
  // Neighbour 3.2 behind: driving forward at any speed opens the gap.
  for (double u : {0.1, 1.0, 10.0}) {
    const SafetyResult r = safety_filter(kSp, q, {u, 0.3}, {robot_at({-3.2, 0.0})});
    EXPECT_FALSE(r.modified) << u;
    EXPECT_EQ(r.cmd.u, u);
    EXPECT_EQ(r.cmd.omega, 0.3);
  }
  // Neighbour ahead: backing away is not modified either.
  const SafetyResult b = safety_filter(kSp, q, {-10.0, 0.0}, {robot_at({3.2, 0.0})});
  EXPECT_FALSE(b.modified);
  EXPECT_EQ(b.cmd.u, -10.0);
  // Driving at a far neighbour slowly enough is not modified.
  const SafetyResult f = safety_filter(kSp, q, {0.5, 0.0}, {robot_at({10.0, 0.0})});
  EXPECT_FALSE(f.modified);
}

TEST(Safety, DrivingAtANeighbourAtTheBarrierIsStopped) {
  const double rs = kSp.r + kSp.margin;
  const Pose q{0.0, 0.0, 0.0};
  const SafetyResult r = safety_filter(kSp, q, {1.0, 0.5}, {robot_at({rs, 0.0})});
  EXPECT_TRUE(r.modified);
  EXPECT_NEAR(r.cmd.u, 0.0, 1e-9);
  EXPECT_EQ(r.cmd.omega, 0.5);  // omega is kept
  // An obstacle's radius widens the barrier.
  const SafetyResult o = safety_filter(kSp, q, {1.0, 0.0}, {obstacle_at({rs + 1.0, 0.0}, 1.0)});
  EXPECT_TRUE(o.modified);
  EXPECT_NEAR(o.cmd.u, 0.0, 1e-9);
  // Near the barrier: the bound is gamma share h / (2 |p_ij . e|).
  const double d = 4.0;
  const SafetyResult n = safety_filter(kSp, q, {5.0, 0.0}, {robot_at({d, 0.0})});
  EXPECT_TRUE(n.modified);
  EXPECT_NEAR(n.cmd.u, kSp.gamma * 0.5 * (d * d - rs * rs) / (2.0 * d), 1e-12);
  const SafetyResult no = safety_filter(kSp, q, {5.0, 0.0}, {obstacle_at({d + 1.0, 0.0}, 1.0)});
  const double rso = rs + 1.0;
  EXPECT_NEAR(no.cmd.u, kSp.gamma * 1.0 * ((d + 1) * (d + 1) - rso * rso) / (2.0 * (d + 1)), 1e-12);
}

TEST(Safety, NeverIncreasesSpeedOrFlipsItsSignOutsideTheBarrier) {
  std::mt19937 rng(17);
  int modified = 0;
  for (int n = 0; n < 5000; ++n) {
    const Pose q{uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, -kPi, kPi)};
    std::vector<Neighbour> nbs;
    const int count = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < count; ++k) {
      const bool obs = rng() % 3 == 0;
      const double rad = obs ? uniform(rng, 0.5, 1.5) : 0.0;
      const double dist = kSp.r + kSp.margin + rad + uniform(rng, 0.0, 4.0);
      const double a = uniform(rng, -kPi, kPi);
      const Eigen::Vector2d p = q.position() + dist * Eigen::Vector2d(std::cos(a), std::sin(a));
      nbs.push_back(obs ? obstacle_at(p, rad) : robot_at(p));
    }
    const Command c{uniform(rng, -3, 3), uniform(rng, -1, 1)};
    const SafetyResult r = safety_filter(kSp, q, c, nbs);
    ASSERT_LE(std::abs(r.cmd.u), std::abs(c.u)) << n;
    ASSERT_GE(r.cmd.u * c.u, 0.0) << n;
    ASSERT_EQ(r.cmd.omega, c.omega);
    ASSERT_EQ(r.modified, r.cmd.u != c.u);
    if (r.modified) ++modified;
  }
  EXPECT_GT(modified, 100);
}

// A side-on encounter: two agents heading for a common point, each outside the other's
// forward cone at the start (so the paper's guard cannot see the other).
struct Encounter {
  Pose a, b;
};

std::vector<Encounter> side_on_encounters(int count, double alpha) {
  std::mt19937 rng(4242);
  std::vector<Encounter> out;
  while (static_cast<int>(out.size()) < count) {
    const Eigen::Vector2d c(uniform(rng, -2, 2), uniform(rng, -2, 2));
    const double la = uniform(rng, 8.0, 14.0), lb = uniform(rng, 8.0, 14.0);
    const double ta = uniform(rng, -kPi, kPi);
    const double tb = ta + (rng() % 2 ? 1.0 : -1.0) * uniform(rng, 0.9, 2.2);  // crossing angle
    // Agent at c - l (cos t, sin t), heading t: it drives through c.
    const Pose a{c.x() - la * std::cos(ta), c.y() - la * std::sin(ta), ta};
    const Pose b{c.x() - lb * std::cos(tb), c.y() - lb * std::sin(tb), wrap_angle(tb)};
    if ((a.position() - b.position()).norm() < 6.0) continue;
    if (std::abs(bearing(a, b.position())) <= alpha || std::abs(bearing(b, a.position())) <= alpha)
      continue;
    out.push_back({a, b});
  }
  return out;
}

enum class Control { filter, paper_strategy };

// Smallest distance over 20 s with dt 0.01; each agent's nominal command is u = 1.
double run_encounter(const Encounter& e, Control ctl) {
  const AvoidanceParams ap;  // r 3, R_d 6, alpha pi/6, beta pi/12, k_i 10
  const double dt = 0.01;
  Pose q[2] = {e.a, e.b};
  Eigen::Vector2d v[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  double dmin = (q[0].position() - q[1].position()).norm();
  for (int k = 0; k < 2000; ++k) {
    Command c[2];
    for (int i = 0; i < 2; ++i) {
      const int j = 1 - i;
      const std::vector<Neighbour> nb = {robot_at(q[j].position(), v[j], j)};
      const Command nominal{1.0, 0.0};
      c[i] = ctl == Control::filter ? safety_filter(kSp, q[i], nominal, nb).cmd
                                    : switching_strategy(ap, q[i], nominal, nb, {}, 1.0).cmd;
    }
    for (int i = 0; i < 2; ++i) {
      const Pose next = integrate_unicycle(q[i], c[i], dt);
      v[i] = (next.position() - q[i].position()) / dt;
      q[i] = next;
    }
    dmin = std::min(dmin, (q[0].position() - q[1].position()).norm());
  }
  return dmin;
}

TEST(SafetyClosedLoop, SideOnEncountersNeverGetCloserThanR) {
  const std::vector<Encounter> es = side_on_encounters(60, AvoidanceParams{}.alpha);
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < es.size(); ++k) {
    const double d = run_encounter(es[k], Control::filter);
    EXPECT_GT(d, kSp.r) << "encounter " << k;
    closest = std::min(closest, d);
  }
  // Some pairs were held right at the barrier r + margin: the filter, not luck, kept them apart.
  EXPECT_LT(closest, kSp.r + kSp.margin + 0.05);
}

TEST(SafetyClosedLoop, ThePapersStrategyAloneIsBlindToSideOnEncounters) {
  // The paper's guarantee is pairwise and only for a neighbour inside the forward cone
  // (spec section 4): two agents closing in side-on, each outside the other's cone, are not
  // guarded. The same encounters that the filter keeps apart come closer than r here in at
  // least one case; this documents the limitation that mode `safe` exists for.
  const std::vector<Encounter> es = side_on_encounters(60, AvoidanceParams{}.alpha);
  int violations = 0;
  double worst = std::numeric_limits<double>::infinity();
  for (const Encounter& e : es) {
    const double d = run_encounter(e, Control::paper_strategy);
    worst = std::min(worst, d);
    if (d < kSp.r) ++violations;
  }
  EXPECT_GE(violations, 1);
  EXPECT_LT(worst, kSp.r);
}

TEST(SafetyClosedLoop, AgentDrivingAtAnObstacleKeepsItsDistance) {
  const Neighbour obs = obstacle_at({10.0, 0.0}, 1.0);
  for (double y0 : {0.0, 1.0, 2.5, -3.0}) {
    Pose q{0.0, y0, 0.0};
    double dmin = std::numeric_limits<double>::infinity();
    bool modified = false;
    for (int k = 0; k < 2000; ++k) {
      // Aim at the obstacle's centre each step.
      const double err =
          wrap_angle(std::atan2(obs.position.y() - q.y, obs.position.x() - q.x) - q.theta);
      const SafetyResult r = safety_filter(kSp, q, {1.0, 2.0 * err}, {obs});
      modified = modified || r.modified;
      q = integrate_unicycle(q, r.cmd, 0.01);
      dmin = std::min(dmin, (q.position() - obs.position).norm() - obs.radius);
    }
    EXPECT_GT(dmin, kSp.r) << "y0 " << y0;  // distance to the obstacle's surface
    EXPECT_LT(dmin, kSp.r + kSp.margin + 0.05) << "y0 " << y0;  // and it did get close
    EXPECT_TRUE(modified);
  }
}

}  // namespace
}  // namespace covsim
