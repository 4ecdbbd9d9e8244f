// The barrier-certificate speed filter (mode: safe), and why the project has it: the paper's
// switching strategy guards only neighbours inside the forward cone.
#include "covsim/core/safety.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "covsim/core/strategy.hpp"
#include "covsim/core/unicycle.hpp"
#include "covsim/world/kinematic_world.hpp"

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

const SafetyParams kSp{};  // r 3, margin 0.05, gamma 2, look-ahead 0.25
const RobotProfile& ideal() { return *find_profile("ideal"); }
const RobotProfile& jackal() { return *find_profile("jackal"); }

SafetyInput input(const Pose& q, const Command& nominal) {
  SafetyInput in;
  in.q = q;
  in.nominal = nominal;
  in.previous = nominal;
  return in;
}

SafetyResult filter(const Pose& q, const Command& c, const std::vector<Neighbour>& nb,
                    const RobotProfile& p = ideal()) {
  return safety_filter(kSp, p, input(q, c), nb);
}

Eigen::Vector2d ahead_of(const Pose& q) {
  return q.position() + kSp.lookahead * Eigen::Vector2d(std::cos(q.theta), std::sin(q.theta));
}

// dg/dt of the pair barrier's gap for robot q (command c) against a still robot n, and g.
std::pair<double, double> pair_rate(const Pose& q, const Command& c, const Neighbour& n) {
  const double l = kSp.lookahead;
  const Eigen::Vector2d e(std::cos(q.theta), std::sin(q.theta)), nn(-e.y(), e.x());
  const Eigen::Vector2d d = ahead_of(q) - ahead_of({n.position.x(), n.position.y(), n.heading});
  return {d.normalized().dot(c.u * e + l * c.omega * nn), d.norm() - (kSp.r + kSp.margin + 2 * l)};
}

// The axle's pair barrier, which keeps the distance: the axle closes on n at most half of
// closing_speed_bound, at the heading now and, while outside, over the turn's whole arc.
bool meets_axle_pair_barrier(const RobotProfile& p, const SafetyInput& in, const Command& c,
                             const Neighbour& n) {
  const Eigen::Vector2d towards = (n.position - in.q.position()).normalized();
  const double g = (n.position - in.q.position()).norm() - (kSp.r + kSp.margin);
  const double bound =
      0.5 * closing_speed_bound(g, kSp.gamma, 2.0 * braking_budget(p, kSp.lookahead).axle, in.dt);
  const Eigen::Vector2d e(std::cos(in.q.theta), std::sin(in.q.theta));
  if (e.dot(towards) * c.u > bound + 1e-9) return false;
  if (!(bound > 0.0)) return true;
  const auto [lo, hi] =
      closing_range(heading_arc(p, in.q.theta, in.previous.omega, in.dt), towards);
  return lo * c.u <= bound + 1e-9 && hi * c.u <= bound + 1e-9;
}

// The steering barrier as the header states it, for robot `in` of profile p against robot n:
// the look-ahead point closes at most half of closing_speed_bound, at the heading now and, while
// outside, at the turn's arc's ends and middle.
bool meets_pair_barrier(const RobotProfile& p, const SafetyInput& in, const Command& c,
                        const Neighbour& n) {
  const double l = kSp.lookahead;
  const Eigen::Vector2d d = ahead_of({n.position.x(), n.position.y(), n.heading}) - ahead_of(in.q);
  const double g = d.norm() - (kSp.r + kSp.margin + 2 * l);
  const double bound =
      0.5 * closing_speed_bound(g, kSp.gamma, 2.0 * braking_budget(p, l).point, in.dt);
  auto closing = [&](double phi) {
    const Eigen::Vector2d e(std::cos(phi), std::sin(phi)), nn(-e.y(), e.x());
    return d.normalized().dot(c.u * e + l * c.omega * nn);
  };
  if (closing(in.q.theta) > bound + 1e-9) return false;
  if (!(bound > 0.0)) return true;
  const HeadingArc arc = heading_arc(p, in.q.theta, in.previous.omega, in.dt);
  for (const double f : {arc.lo, 0.5 * (arc.lo + arc.hi), arc.hi}) {
    if (closing(in.q.theta + f) > bound + 1e-9) return false;
  }
  return true;
}

TEST(Safety, NoNeighboursLeavesTheCommandUnchanged) {
  const Command c{1.7, -0.4};
  const SafetyResult r = filter({1, 2, 0.3}, c, {});
  EXPECT_FALSE(r.modified);
  EXPECT_FALSE(r.binding);
  EXPECT_EQ(r.cmd.u, c.u);
  EXPECT_EQ(r.cmd.omega, c.omega);
}

TEST(Safety, MovingAwayFromACloseNeighbourIsNotModified) {
  const Pose q{0.0, 0.0, 0.0};
  for (double u : {0.1, 1.0, 10.0}) {
    const SafetyResult r = filter(q, {u, 0.0}, {robot_at({-4.0, 0.0})});
    EXPECT_FALSE(r.modified) << u;
  }
  const SafetyResult b = filter(q, {-10.0, 0.0}, {robot_at({4.0, 0.0})});
  EXPECT_FALSE(b.modified);
  const SafetyResult f = filter(q, {0.5, 0.0}, {robot_at({12.0, 0.0})});
  EXPECT_FALSE(f.modified);
}

TEST(Safety, TheBarrierHoldsAndTheFilterSteersRatherThanOnlyBrakes) {
  const Pose q{0.0, 0.0, 0.0};
  // Dead ahead, 4 m: the approach is cut to the barrier's rate, exactly.
  const Neighbour ahead = robot_at({4.0, 0.0});
  const SafetyResult r = filter(q, {2.0, 0.0}, {ahead});
  ASSERT_TRUE(r.modified);
  EXPECT_TRUE(r.binding);
  const auto [rate, g] = pair_rate(q, r.cmd, ahead);
  EXPECT_NEAR(rate, -kSp.gamma * 0.5 * (g - kBarrierHold), 1e-9);
  // A neighbour ahead and to the left: the filter turns right as well as slowing down.
  const Neighbour left = robot_at({3.9, 1.0});
  const SafetyResult s = filter(q, {2.0, 0.0}, {left});
  ASSERT_TRUE(s.modified);
  EXPECT_LT(s.cmd.omega, 0.0);
  EXPECT_GT(s.cmd.u, 0.0);
}

TEST(Safety, BesideAnObstacleTheTurnInPlaceIsFree) {
  // On the obstacle's barrier, facing it: turning in place is allowed, driving at it is not.
  const Neighbour obs = obstacle_at({kSp.r + kSp.margin + 1.0, 0.0}, 1.0);
  const SafetyResult t = filter({0.0, 0.0, 0.0}, {1.0, 1.0}, {obs});
  EXPECT_NEAR(t.cmd.u, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(t.cmd.omega, 1.0);
}

TEST(Safety, ClosingSpeedBoundIsTheBrakingDistanceAndEasesIn) {
  const double dt = 0.01, a = 2.0, gamma = 2.0;
  for (double g : {0.01, 0.1, 0.5, 1.0, 2.0, 5.0, 20.0}) {
    const double v = closing_speed_bound(g, gamma, a, dt);
    const double G = g - kBarrierHold;
    EXPECT_LE(v, gamma * G + 1e-12) << g;
    // After one step at v, braking at a stops within what is left.
    EXPECT_LE(v * dt + v * v / (2 * a), G + 1e-9) << g;
    EXPECT_TRUE(v == gamma * G || std::abs(v * dt + v * v / (2 * a) - G) < 1e-9) << g;
  }
  // The hold band asks nothing, inside asks the gap opened, and the ideal profile is linear.
  EXPECT_EQ(closing_speed_bound(0.5 * kBarrierHold, gamma, a, dt), 0.0);
  EXPECT_DOUBLE_EQ(closing_speed_bound(-0.1, gamma, a, dt), -0.2);
  EXPECT_DOUBLE_EQ(closing_speed_bound(10.0, gamma, braking_budget(ideal(), 0.25).axle, dt),
                   gamma * (10.0 - kBarrierHold));
  EXPECT_DOUBLE_EQ(braking_budget(jackal(), 0.25).axle, 0.5 * jackal().max_linear_deceleration);
  EXPECT_DOUBLE_EQ(braking_budget(jackal(), 0.25).point,
                   0.5 * 0.25 * jackal().max_angular_acceleration);
}

TEST(Safety, BrakingTheTurnKeepsTheArcsEnd) {
  const RobotProfile& p = jackal();
  const double dt = 0.01, a = p.max_angular_acceleration;
  double theta = 0.3, omega = 2.5;
  const HeadingArc first = heading_arc(p, theta, omega, dt);
  EXPECT_LE(first.lo, 0.0);
  EXPECT_GT(first.hi, 0.0);
  const double end = theta + first.hi;
  while (omega > 0.0) {
    omega = std::max(0.0, omega - a * dt);
    theta += omega * dt;
    const HeadingArc arc = heading_arc(p, theta, omega, dt);
    EXPECT_LE(theta + arc.hi, end + 1e-9);
    EXPECT_GE(theta, first.theta);
  }
  EXPECT_LE(theta, end + 1e-9);
  // The closing share over an arc that passes straight at the thing is 1.
  const auto [lo, hi] = closing_range({0.0, -0.2, 0.2}, {1.0, 0.0});
  EXPECT_DOUBLE_EQ(hi, 1.0);
  EXPECT_NEAR(lo, std::cos(0.2), 1e-12);
  const auto [lo2, hi2] = closing_range({kPi - 0.1, 0.0, 0.2}, {1.0, 0.0});
  EXPECT_DOUBLE_EQ(lo2, -1.0);
  EXPECT_NEAR(hi2, std::cos(kPi - 0.1), 1e-12);
  EXPECT_EQ(heading_arc(ideal(), 1.0, 3.0, dt).hi, 0.0);
}

TEST(Safety, ResultMeetsEveryBarrierAndLimitAndIsTheNearestSuchCommand) {
  std::mt19937 rng(17);
  int modified = 0, feasible = 0, steering = 0;
  for (int n = 0; n < 400; ++n) {
    const Pose q{uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, -kPi, kPi)};
    std::vector<Neighbour> nbs;
    const int count = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < count; ++k) {
      const double dist = kSp.r + kSp.margin + 4 * kSp.lookahead + uniform(rng, 0.0, 3.0);
      const double a = uniform(rng, -kPi, kPi);
      Neighbour nb = robot_at(q.position() + dist * Eigen::Vector2d(std::cos(a), std::sin(a)));
      nb.heading = uniform(rng, -kPi, kPi);
      nbs.push_back(nb);
    }
    SafetyInput in = input(q, {uniform(rng, -2, 2), uniform(rng, -2, 2)});
    in.previous = {uniform(rng, -1, 1), uniform(rng, -1, 1)};
    const RobotProfile& p = jackal();
    const SafetyResult r = safety_filter(kSp, p, in, nbs);
    // Neighbours outside the barriers (the points are at most 2 l nearer than the centres);
    // a barrier cut to what the limits can give is the infeasible test's case.
    if (!r.feasible || r.capped) continue;
    ++feasible;
    auto within_limits = [&](const Command& c) {
      const DriveCommand d = drive_command(p, in.previous, c, in.dt);
      return std::abs(d.cmd.u - c.u) < 1e-9 && std::abs(d.cmd.omega - c.omega) < 1e-9;
    };
    auto hard = [&](const Command& c) {
      for (const Neighbour& nb : nbs) {
        if (!meets_axle_pair_barrier(p, in, c, nb)) return false;
      }
      return within_limits(c);
    };
    auto steered = [&](const Command& c) {
      for (const Neighbour& nb : nbs) {
        if (!meets_pair_barrier(p, in, c, nb)) return false;
      }
      return hard(c);
    };
    ASSERT_TRUE(hard(r.cmd)) << n << " u " << r.cmd.u << " w " << r.cmd.omega << " prev "
                             << in.previous.u << " " << in.previous.omega << " nominal "
                             << in.nominal.u << " " << in.nominal.omega;
    // The steering barriers are kept where they can be met with the others.
    const bool kept = steered(r.cmd);
    steering += kept ? 1 : 0;
    // No command on a fine grid around it that is allowed is nearer to the wish; none meets
    // the steering barriers too where they were dropped.
    const double l = kSp.lookahead;
    auto cost = [&](const Command& c) {
      return std::pow(c.u - in.nominal.u, 2) + std::pow(l * (c.omega - in.nominal.omega), 2);
    };
    const double best = cost(r.cmd);
    for (int a = -20; a <= 20; ++a) {
      for (int b = -20; b <= 20; ++b) {
        const Command c{in.previous.u + a * 0.01, in.previous.omega + b * 0.0125};
        if (kept ? steered(c) : hard(c)) {
          ASSERT_GE(cost(c), best - 1e-9) << n;
        }
        if (!kept) {
          ASSERT_FALSE(steered(c)) << n;
        }
      }
    }
    if (r.modified) ++modified;
  }
  EXPECT_GT(steering, 300);
  EXPECT_GT(feasible, 300);
  EXPECT_GT(modified, 100);
}

TEST(Safety, TheArenaKeepsTheBodyInsideD) {
  SafetyInput in = input({1.0, 5.0, kPi}, {1.0, 0.0});
  in.arena = Domain{0, 0, 10, 10};
  in.body_radius = 0.4;
  Pose q = in.q;
  double closest = 1e9;
  for (int k = 0; k < 1000; ++k) {
    in.q = q;
    const SafetyResult r = safety_filter(kSp, ideal(), in, {});
    q = integrate_unicycle(q, r.cmd, 0.01);
    closest = std::min(closest, q.x - 0.4);
  }
  EXPECT_GE(closest, 0.0);
  // The look-ahead point is l ahead: facing the edge, the body stops 2 l + margin short of it.
  EXPECT_GE(closest, kSp.margin - 1e-3);
  EXPECT_LT(closest, 2 * kSp.lookahead + kSp.margin + 0.05);
}

TEST(Safety, ABarrierAsksAtMostWhatTheLimitsCanGive) {
  // Between two robots 3 m apart (inside both barriers) at full speed forward: the one ahead
  // asks for braking harder than the motors can, so it gets full braking; the one behind is
  // left as the robot moves away from it.
  SafetyInput in = input({0, 0, 0}, {2.0, 0.0});
  in.previous = {2.0, 0.0};
  const SafetyResult r =
      safety_filter(kSp, jackal(), in, {robot_at({1.5, 0.0}), robot_at({-1.5, 0.0})});
  EXPECT_TRUE(r.feasible);
  EXPECT_TRUE(r.capped);
  EXPECT_NEAR(r.cmd.u, 2.0 - jackal().max_linear_deceleration * 0.01, 1e-9);
  // With the ideal profile nothing is cut: it has no limits.
  EXPECT_FALSE(safety_filter(kSp, ideal(), in, {robot_at({1.5, 0.0})}).capped);
}

TEST(Safety, InfeasibleBarriersDegradeWithinTheLimitsAndSaySo) {
  // Squeezed: the robot behind is so near that opening from it asks for more than the top
  // speed, the one ahead for more than full braking. Both are cut to what the limits give,
  // which no one command meets; they are relaxed by one common slack, which lands half way
  // between full braking and the top speed of 2 m/s.
  SafetyInput in = input({0, 0, 0}, {2.0, 0.0});
  in.previous = {2.0, 0.0};
  const SafetyResult r =
      safety_filter(kSp, jackal(), in, {robot_at({1.5, 0.0}), robot_at({-0.9, 0.0})});
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.infeasible_robot);
  EXPECT_FALSE(r.infeasible_obstacle);
  EXPECT_NEAR(r.cmd.u, 2.0 - 0.5 * jackal().max_linear_deceleration * 0.01, 1e-6);
  EXPECT_NEAR(r.cmd.omega, 0.0, 1e-9);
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
      Neighbour other = robot_at(q[j].position(), v[j], j);
      other.heading = q[j].theta;
      const std::vector<Neighbour> nb = {other};
      const Command nominal{1.0, 0.0};
      c[i] = ctl == Control::filter ? safety_filter(kSp, ideal(), input(q[i], nominal), nb).cmd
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
  EXPECT_LT(closest, kSp.r + kSp.margin + 2 * kSp.lookahead + 0.05);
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
      const SafetyResult r = filter(q, {1.0, 2.0 * err}, {obs});
      modified = modified || r.modified;
      q = integrate_unicycle(q, r.cmd, 0.01);
      dmin = std::min(dmin, (q.position() - obs.position).norm() - obs.radius);
    }
    EXPECT_GT(dmin, kSp.r) << "y0 " << y0;  // distance to the obstacle's surface
    // It got close: facing the obstacle, the look-ahead point keeps the body 2 l farther.
    EXPECT_LT(dmin, kSp.r + kSp.margin + 2 * kSp.lookahead + 0.1) << "y0 " << y0;
    EXPECT_TRUE(modified);
  }
}

// Robots driving to goals at `speed` through the whole safe-mode chain of the simulation:
// filter (with the deadlock rule), then the profile's drive, then the exact unicycle.
struct Traffic {
  std::vector<Pose> q;
  std::vector<Eigen::Vector2d> goal;
  double speed = 0.35;
  double min_distance = std::numeric_limits<double>::infinity();
  std::vector<double> arrived;  ///< time of arrival, or -1
  int deadlocks = 0;
  int infeasible = 0;           ///< steps on which no command met every barrier within the limits
  double longest_still = 0.0;   ///< longest time a robot not yet arrived stood (< 1 cm/s)
  bool paper_strategy = false;  ///< the paper's switching strategy alone instead of the filter

  void run(double seconds, const RobotProfile& p) {
    const double dt = 0.01;
    const std::size_t n = q.size();
    std::vector<Command> cmd(n);
    std::vector<DeadlockState> dl(n);
    std::vector<double> still(n, 0.0);
    arrived.assign(n, -1.0);
    for (int k = 0; k * dt < seconds; ++k) {
      const double t = k * dt;
      std::vector<Command> next(n);
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<Neighbour> nb;
        for (std::size_t j = 0; j < n; ++j) {
          if (j == i || (q[j].position() - q[i].position()).norm() > 8.0) continue;
          Neighbour o = robot_at(q[j].position(), Eigen::Vector2d::Zero(), static_cast<int>(j));
          o.heading = q[j].theta;
          nb.push_back(o);
        }
        const bool done = (goal[i] - q[i].position()).norm() < 0.2;
        if (done && arrived[i] < 0) arrived[i] = t;
        SafetyInput in = input(q[i], done ? Command{} : go_to(q[i], goal[i], speed, 2.0));
        in.previous = cmd[i];
        if (paper_strategy) {
          AvoidanceParams ap;
          ap.k_i = 10.558488859080224;  // the paper scene's k_i
          const Command c = switching_strategy(ap, q[i], in.nominal, nb, {}, 1.0).cmd;
          next[i] = drive_command(p, cmd[i], c, dt).cmd;
          continue;
        }
        in.escape = escaping(dl[i], t);
        in.escape_angle = escape_angle(kSp, dl[i]);
        const SafetyResult r = safety_filter(kSp, p, in, nb);
        infeasible += r.feasible ? 0 : 1;
        if (update_deadlock(kSp, dl[i], r, in.nominal, t, dt)) ++deadlocks;
        next[i] = drive_command(p, cmd[i], r.cmd, dt).cmd;
      }
      for (std::size_t i = 0; i < n; ++i) {
        cmd[i] = next[i];
        const Pose before = q[i];
        q[i] = integrate_unicycle(q[i], cmd[i], dt);
        const bool moving = (q[i].position() - before.position()).norm() > 0.01 * dt;
        still[i] = moving || arrived[i] >= 0 ? 0.0 : still[i] + dt;
        longest_still = std::max(longest_still, still[i]);
      }
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
          min_distance = std::min(min_distance, (q[i].position() - q[j].position()).norm());
    }
  }
};

TEST(SafetyClosedLoop, SideOnCrossingPassesWhateverTheHeadStart) {
  // One robot from the west, one from the south, both at 0.35 m/s towards the crossing; a
  // filter that only brakes holds both still for ever (a^2 - b^2 of their distances to the
  // crossing stays constant while both brake).
  for (double behind : {0.0, 0.5, 1.0, 2.0}) {
    Traffic tr;
    tr.q = {{-8.0, 0.0, 0.0}, {0.0, -8.0 - behind, kPi / 2}};
    tr.goal = {{12.0, 0.0}, {0.0, 12.0}};
    tr.run(150.0, jackal());
    EXPECT_GE(tr.arrived[0], 0.0) << "head start " << behind;
    EXPECT_GE(tr.arrived[1], 0.0) << "head start " << behind;
    EXPECT_GE(tr.min_distance, kSp.r + kSp.margin) << "head start " << behind;
    EXPECT_EQ(tr.infeasible, 0) << "head start " << behind;
  }
}

TEST(SafetyClosedLoop, HeadOnDeadlockIsDetectedAndResolved) {
  // Exactly head-on: the barrier holds both still (the wish is along the barrier's normal),
  // the deadlock rule turns both to the right and they pass.
  Traffic tr;
  tr.q = {{-6.0, 0.0, 0.0}, {6.0, 0.0, kPi}};
  tr.goal = {{8.0, 0.0}, {-8.0, 0.0}};
  tr.run(120.0, jackal());
  EXPECT_GE(tr.deadlocks, 1);
  EXPECT_GE(tr.arrived[0], 0.0);
  EXPECT_GE(tr.arrived[1], 0.0);
  EXPECT_GE(tr.min_distance, kSp.r + kSp.margin);
  EXPECT_EQ(tr.infeasible, 0);
}

// 20 robots, starts and goals at random in 30 x 30 m, each set at least 4 m apart: three
// times the paper scene's density, every path crossing others.
Traffic twenty_robots() {
  std::mt19937 rng(99);
  Traffic tr;
  auto scatter = [&](std::vector<Eigen::Vector2d>& pts) {
    while (pts.size() < 20) {
      const Eigen::Vector2d p(uniform(rng, 0, 30), uniform(rng, 0, 30));
      bool clear = true;
      for (const Eigen::Vector2d& o : pts) clear = clear && (o - p).norm() >= 4.0;
      if (clear) pts.push_back(p);
    }
  };
  std::vector<Eigen::Vector2d> starts, goals;
  scatter(starts);
  scatter(goals);
  for (const Eigen::Vector2d& p : starts) tr.q.push_back({p.x(), p.y(), uniform(rng, -kPi, kPi)});
  tr.goal = goals;
  tr.speed = 0.5;
  return tr;
}

TEST(SafetyClosedLoop, TwentyRobotsToRandomGoalsKeepMovingAndMostArrive) {
  Traffic tr = twenty_robots();
  tr.run(200.0, jackal());
  int arrived = 0;
  for (double a : tr.arrived) arrived += a >= 0.0 ? 1 : 0;
  EXPECT_GE(arrived, 15);
  EXPECT_LT(tr.longest_still, 30.0);
  EXPECT_GE(tr.min_distance, kSp.r + kSp.margin - 1e-3);
}

// The README's encounter table: the side-on crossings and the 20 robots, the safety layer
// against the paper's switching strategy alone (both through the jackal's drive). The
// numbers are recorded as test properties; the assertions are the safety layer's.
TEST(SafetyClosedLoop, EncounterTable) {
  for (int paper = 0; paper < 2; ++paper) {
    for (double behind : {0.0, 0.5, 1.0, 2.0}) {
      Traffic tr;
      tr.paper_strategy = paper != 0;
      tr.q = {{-8.0, 0.0, 0.0}, {0.0, -8.0 - behind, kPi / 2}};
      tr.goal = {{12.0, 0.0}, {0.0, 12.0}};
      tr.run(150.0, jackal());
      const double through = std::max(tr.arrived[0], tr.arrived[1]);
      const bool both = tr.arrived[0] >= 0.0 && tr.arrived[1] >= 0.0;
      const std::string key = std::string(paper ? "paper" : "safe") + "_side_on_" +
                              std::to_string(static_cast<int>(behind * 10));
      RecordProperty(key + "_both_arrived_s", both ? std::to_string(through) : "never");
      RecordProperty(key + "_min_distance_m", std::to_string(tr.min_distance));
      if (!paper) {
        EXPECT_TRUE(both && tr.min_distance >= kSp.r + kSp.margin - 1e-3);
      }
    }
    Traffic tr = twenty_robots();
    tr.paper_strategy = paper != 0;
    tr.run(200.0, jackal());
    int arrived = 0;
    for (double a : tr.arrived) arrived += a >= 0.0 ? 1 : 0;
    const std::string key = std::string(paper ? "paper" : "safe") + "_twenty";
    RecordProperty(key + "_arrived", arrived);
    RecordProperty(key + "_min_distance_m", std::to_string(tr.min_distance));
    RecordProperty(key + "_longest_still_s", std::to_string(tr.longest_still));
  }
}

}  // namespace
}  // namespace covsim
