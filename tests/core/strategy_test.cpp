// The switching strategy (26)-(27) and the rear-footprint rule, as single decisions and
// in closed loop with the exact unicycle integrator and the kinematic world.
#include "covsim/core/strategy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "covsim/world/kinematic_world.hpp"

namespace covsim {
namespace {

constexpr double kTurn = 1.0;

AvoidanceParams paper_params() {
  AvoidanceParams ap;
  ap.r = 3.0;
  ap.R_d = 6.0;
  ap.alpha = kPi / 6.0;
  ap.beta = kPi / 12.0;
  ap.k_i = 10.0;
  ap.obstacles_as_neighbours = true;  // the paper's rule; the surface rule has its own tests
  return ap;
}

Neighbour robot_at(Eigen::Vector2d p, Eigen::Vector2d v = Eigen::Vector2d::Zero(), int id = 0) {
  Neighbour n;
  n.position = p;
  n.velocity = v;
  n.id = id;
  return n;
}

Neighbour obstacle_at(Eigen::Vector2d p, double radius, int id = 0) {
  Neighbour n;
  n.position = p;
  n.radius = radius;
  n.id = id;
  n.is_obstacle = true;
  return n;
}

// A point at distance d and body-frame bearing phi from pose q.
Eigen::Vector2d at_bearing(const Pose& q, double d, double phi) {
  return q.position() + d * Eigen::Vector2d(std::cos(q.theta + phi), std::sin(q.theta + phi));
}

const Command kNominal{0.4, 0.15};

TEST(Strategy, NothingInViewKeepsTheNominalCommand) {
  const AvoidanceParams ap = paper_params();
  const Pose q{1.0, 2.0, 0.3};
  const std::vector<Neighbour> nbs = {
      robot_at(at_bearing(q, 7.0, 0.0)),          // ahead but beyond R_d
      robot_at(at_bearing(q, 4.0, 0.6)),          // near but outside the cone (alpha = 0.52)
      robot_at(at_bearing(q, 4.0, kPi)),          // behind
      obstacle_at(at_bearing(q, 7.5, 0.1), 1.0),  // obstacle beyond R_d + r_o = 7
  };
  for (const Neighbour& n : nbs) EXPECT_FALSE(in_view(ap, q, n));
  const StrategyResult r = switching_strategy(ap, q, kNominal, nbs, {}, kTurn);
  EXPECT_EQ(r.which, StrategyCase::coverage);
  EXPECT_EQ(r.neighbour, -1);
  EXPECT_EQ(r.cmd.u, kNominal.u);
  EXPECT_EQ(r.cmd.omega, kNominal.omega);
  const StrategyResult none = switching_strategy(ap, q, kNominal, {}, {}, kTurn);
  EXPECT_EQ(none.which, StrategyCase::coverage);
  EXPECT_EQ(none.cmd.u, kNominal.u);
}

TEST(Strategy, InViewUsesPairRadiiForObstacles) {
  const AvoidanceParams ap = paper_params();
  const Pose q{0.0, 0.0, 0.0};
  // Centre 6.5 away: outside R_d for a robot, inside R_d + 1 for an obstacle of radius 1.
  EXPECT_FALSE(in_view(ap, q, robot_at({6.5, 0.0})));
  EXPECT_TRUE(in_view(ap, q, obstacle_at({6.5, 0.0}, 1.0)));
  EXPECT_TRUE(in_view(ap, q, robot_at(at_bearing(q, 5.0, 0.5))));
  EXPECT_FALSE(in_view(ap, q, robot_at(at_bearing(q, 5.0, 0.53))));
}

TEST(Strategy, DeadAheadBacksAwayAndKeepsNominalOmega) {
  const AvoidanceParams ap = paper_params();
  const Pose q{2.0, -1.0, 1.0};
  for (double phi : {0.0, 0.1, -0.2}) {
    const std::vector<Neighbour> nbs = {robot_at(at_bearing(q, 5.0, phi), {0.3, -0.2})};
    const StrategyResult r = switching_strategy(ap, q, kNominal, nbs, {}, kTurn);
    EXPECT_EQ(r.which, StrategyCase::avoid_ahead) << phi;
    EXPECT_EQ(r.neighbour, 0);
    EXPECT_EQ(r.cmd.u, -ap.k_i);
    EXPECT_EQ(r.cmd.omega, kNominal.omega);
  }
}

// Bearing rate (27b) with the agent's commanded velocity and the neighbour's velocity.
double bearing_rate(const Pose& q, double u, const Neighbour& n) {
  const Eigen::Vector2d p_ij = q.position() - n.position;
  const Eigen::Vector2d v = u * Eigen::Vector2d(std::cos(q.theta), std::sin(q.theta)) - n.velocity;
  return (p_ij.x() * v.y() - p_ij.y() * v.x()) / p_ij.squaredNorm();
}

TEST(Strategy, BandBacksAwayWithTheBearingRate) {
  const AvoidanceParams ap = paper_params();
  const Pose q{0.5, 0.5, -0.7};
  for (double phi : {0.3, -0.3, 0.45, -0.5}) {
    for (const Eigen::Vector2d& vj : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.8, -0.5)}) {
      const Neighbour n = robot_at(at_bearing(q, 4.5, phi), vj);
      const StrategyResult r = switching_strategy(ap, q, kNominal, {n}, {}, kTurn);
      EXPECT_EQ(r.which, StrategyCase::avoid) << phi;
      EXPECT_EQ(r.cmd.u, -ap.k_i);
      EXPECT_NEAR(r.cmd.omega, bearing_rate(q, -ap.k_i, n), 1e-12) << phi;
      EXPECT_NE(r.cmd.omega, kNominal.omega);
    }
  }
}

TEST(Strategy, BandKeepsTheBearingConstantToSecondOrder) {
  // (27b) turns the agent at the rate of the bearing to j: after one step with the exact
  // integrator phi_ij has moved by O(dt^2), where with omega = 0 it moves by O(dt).
  const AvoidanceParams ap = paper_params();
  const Pose q{0.0, 0.0, 0.4};
  for (double phi : {0.3, -0.4, 0.5}) {
    for (const Eigen::Vector2d& vj : {Eigen::Vector2d(0, 0), Eigen::Vector2d(-1.0, 0.7)}) {
      const Neighbour n = robot_at(at_bearing(q, 4.0, phi), vj);
      const StrategyResult r = switching_strategy(ap, q, kNominal, {n}, {}, kTurn);
      ASSERT_EQ(r.which, StrategyCase::avoid);
      double prev_change = 0.0;
      for (double dt : {1e-2, 5e-3, 2.5e-3}) {
        const Pose q1 = integrate_unicycle(q, r.cmd, dt);
        const Eigen::Vector2d pj1 = n.position + dt * n.velocity;
        const double change = std::abs(wrap_angle(bearing(q1, pj1) - phi));
        EXPECT_LT(change, 20.0 * dt * dt) << "phi " << phi << " dt " << dt;
        if (prev_change > 1e-12) {
          // Halving dt divides the change by about four.
          EXPECT_LT(change, 0.35 * prev_change) << "phi " << phi << " dt " << dt;
        }
        prev_change = change;
        // Without the turn the bearing moves at first order.
        const Pose q0 = integrate_unicycle(q, {r.cmd.u, 0.0}, dt);
        EXPECT_GT(std::abs(wrap_angle(bearing(q0, pj1) - phi)), 10.0 * change + 1e-3 * dt);
      }
    }
  }
}

TEST(Strategy, OfTwoInViewTheOneNearestItsSafetyRadiusDecides) {
  const AvoidanceParams ap = paper_params();
  const Pose q{0.0, 0.0, 0.0};
  // The robot is nearer by centre (5.0, gap 2.0) but the obstacle (radius 1, centre 5.5,
  // gap 5.5 - 4 = 1.5) is nearer its safety radius.
  const Neighbour rob = robot_at(at_bearing(q, 5.0, 0.0));
  const Neighbour obs = obstacle_at(at_bearing(q, 5.5, 0.35), 1.0, 3);
  const StrategyResult r = switching_strategy(ap, q, kNominal, {rob, obs}, {}, kTurn);
  EXPECT_EQ(r.neighbour, 1);
  EXPECT_EQ(r.which, StrategyCase::avoid);  // the obstacle's bearing is in the band
  EXPECT_NEAR(r.cmd.omega, bearing_rate(q, -ap.k_i, obs), 1e-12);
  // Order does not matter.
  const StrategyResult s = switching_strategy(ap, q, kNominal, {obs, rob}, {}, kTurn);
  EXPECT_EQ(s.neighbour, 0);
  EXPECT_EQ(s.which, StrategyCase::avoid);
  // Move the robot closer (gap 1.0): now it decides, dead ahead.
  const Neighbour rob2 = robot_at(at_bearing(q, 4.0, 0.0));
  const StrategyResult t = switching_strategy(ap, q, kNominal, {obs, rob2}, {}, kTurn);
  EXPECT_EQ(t.neighbour, 1);
  EXPECT_EQ(t.which, StrategyCase::avoid_ahead);
  EXPECT_EQ(t.cmd.omega, kNominal.omega);
}

std::vector<RearReading> rear_fan(double alpha, int m, std::optional<double> range_at_centre) {
  std::vector<RearReading> rr;
  for (int k = 0; k < m; ++k) {
    const double b = wrap_angle(kPi - alpha + 2.0 * alpha * k / (m - 1));
    rr.push_back({b, k == m / 2 ? range_at_centre : std::nullopt});
  }
  return rr;
}

TEST(Strategy, RearRuleStopsAndTurnsSoThatTheBearingGrows) {
  const AvoidanceParams ap = paper_params();
  const Pose q{0.0, 0.0, 0.2};
  EXPECT_FALSE(rear_blocked(rear_fan(ap.alpha, 16, std::nullopt), ap.R_d));
  EXPECT_FALSE(rear_blocked(rear_fan(ap.alpha, 16, 6.5), ap.R_d));
  EXPECT_TRUE(rear_blocked(rear_fan(ap.alpha, 16, 2.0), ap.R_d));
  for (double phi : {0.0, 0.1, -0.1, 0.35, -0.4}) {
    const Neighbour n = robot_at(at_bearing(q, 4.5, phi));
    // A reading beyond R_d does not block.
    const StrategyResult free =
        switching_strategy(ap, q, kNominal, {n}, rear_fan(ap.alpha, 16, 6.5), kTurn);
    EXPECT_EQ(free.cmd.u, -ap.k_i) << phi;
    const StrategyResult r =
        switching_strategy(ap, q, kNominal, {n}, rear_fan(ap.alpha, 16, 3.0), kTurn);
    EXPECT_EQ(r.which, StrategyCase::rear_blocked) << phi;
    EXPECT_EQ(r.neighbour, 0);
    EXPECT_EQ(r.cmd.u, 0.0);
    EXPECT_EQ(std::abs(r.cmd.omega), kTurn);
    // A small step of the commanded turn makes |phi| grow.
    const Pose q1 = integrate_unicycle(q, r.cmd, 0.01);
    EXPECT_DOUBLE_EQ(q1.x, q.x);
    EXPECT_DOUBLE_EQ(q1.y, q.y);
    EXPECT_GT(std::abs(bearing(q1, n.position)), std::abs(phi) + 0.009) << phi;
  }
  // Not in view: the rear fan does not matter.
  const StrategyResult c = switching_strategy(ap, q, kNominal, {robot_at(at_bearing(q, 4.5, 1.0))},
                                              rear_fan(ap.alpha, 16, 1.0), kTurn);
  EXPECT_EQ(c.which, StrategyCase::coverage);
  EXPECT_EQ(c.cmd.u, kNominal.u);
}

// Two agents under the paper's strategy alone; neighbour velocity = last step's velocity.
struct PairRun {
  double dmin = std::numeric_limits<double>::infinity();
  int avoid_steps = 0;  // steps in which either agent was not on its nominal command
};

PairRun run_pair(const AvoidanceParams& ap, Pose a, Pose b, const Command& nominal, double dt,
                 double T) {
  PairRun out;
  Eigen::Vector2d va = Eigen::Vector2d::Zero(), vb = Eigen::Vector2d::Zero();
  out.dmin = (a.position() - b.position()).norm();
  const int steps = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < steps; ++k) {
    const StrategyResult ra =
        switching_strategy(ap, a, nominal, {robot_at(b.position(), vb, 1)}, {}, kTurn);
    const StrategyResult rb =
        switching_strategy(ap, b, nominal, {robot_at(a.position(), va, 0)}, {}, kTurn);
    if (ra.which != StrategyCase::coverage || rb.which != StrategyCase::coverage) ++out.avoid_steps;
    const Pose a1 = integrate_unicycle(a, ra.cmd, dt);
    const Pose b1 = integrate_unicycle(b, rb.cmd, dt);
    va = (a1.position() - a.position()) / dt;
    vb = (b1.position() - b.position()) / dt;
    a = a1;
    b = b1;
    out.dmin = std::min(out.dmin, (a.position() - b.position()).norm());
  }
  return out;
}

TEST(StrategyClosedLoop, HeadOnPairKeepsDistanceAboveSafetyRadius) {
  const AvoidanceParams ap = paper_params();
  const Command nominal{0.5, 0.0};
  // Along the line, and with small lateral offsets that put the bearing off the axis.
  for (double offset : {0.0, 0.3, 0.8}) {
    const PairRun run = run_pair(ap, {0.0, 0.0, 0.0}, {20.0, offset, kPi}, nominal, 0.01, 30.0);
    EXPECT_GT(run.dmin, ap.r) << "offset " << offset;
    // 20 m apart closing at 1 m/s: they met within R_d and the strategy acted.
    EXPECT_LT(run.dmin, ap.R_d) << "offset " << offset;
    EXPECT_GT(run.avoid_steps, 0) << "offset " << offset;
  }
}

TEST(StrategyClosedLoop, DrivingAtAStaticObstacleKeepsOutsideTheSafetyRadius) {
  const AvoidanceParams ap = paper_params();
  const Neighbour obs = obstacle_at({12.0, 0.0}, 1.0);
  for (double y0 : {0.0, 0.5, -1.0}) {
    Pose q{0.0, y0, 0.0};
    double dmin = std::numeric_limits<double>::infinity();
    int avoided = 0;
    for (int k = 0; k < 3000; ++k) {
      const StrategyResult r = switching_strategy(ap, q, {0.5, 0.0}, {obs}, {}, kTurn);
      if (r.which != StrategyCase::coverage) ++avoided;
      q = integrate_unicycle(q, r.cmd, 0.01);
      dmin = std::min(dmin, (q.position() - obs.position).norm() - obs.radius);
    }
    EXPECT_GT(dmin, ap.r) << "y0 " << y0;  // distance to the obstacle's surface
    EXPECT_GT(avoided, 0) << "y0 " << y0;
  }
}

struct RearRun {
  bool distance_never_decreased = true;
  bool contact = false;
  int blocked = 0;
  bool neighbour_in_view_at_end = true;
};

// Agent 0 at the origin heading +x; robot 1 ahead inside its cone and within R_d; an obstacle
// behind it within R_d. The agent builds its rear fan (16 rays over bearings pi - alpha ..
// pi + alpha from its centre, range R, ignoring itself) with cast_rays each step; with
// use_fan = false it passes no rear readings to the strategy.
RearRun run_rear(bool use_fan) {
  const AvoidanceParams ap = paper_params();
  const double R = 6.0, body = 0.3;
  const Obstacle behind{Eigen::Vector2d(-5.0, 0.2), 1.0, 1.0};
  KinematicWorld w({{0.0, 0.0, 0.0}, {4.5, 0.3, kPi}}, body, {behind});
  const int m = 16;
  const Command nominal{0.3, 0.0};
  RearRun out;
  double prev = (w.pose(0).position() - behind.centre).norm();
  std::vector<Ray> rays(m);
  std::vector<RayHit> hits;
  for (int step = 0; step < 1000; ++step) {
    const Pose q = w.pose(0);
    std::vector<RearReading> rear;
    for (int k = 0; k < m; ++k) {
      const double rel = kPi - ap.alpha + 2.0 * ap.alpha * k / (m - 1);
      Ray& ray = rays[static_cast<std::size_t>(k)];
      ray.origin = q.position();
      ray.direction = {std::cos(q.theta + rel), std::sin(q.theta + rel)};
      ray.max_range = R;
      ray.ignore_robot = 0;
    }
    w.cast_rays(rays, hits);
    if (use_fan) {
      for (int k = 0; k < m; ++k)
        rear.push_back({wrap_angle(kPi - ap.alpha + 2.0 * ap.alpha * k / (m - 1)),
                        hits[static_cast<std::size_t>(k)].range});
    }
    const std::vector<Neighbour> nbs = {robot_at(w.pose(1).position(), w.velocity(1), 1),
                                        obstacle_at(behind.centre, behind.radius, 0)};
    const StrategyResult r = switching_strategy(ap, q, nominal, nbs, rear, kTurn);
    if (r.which == StrategyCase::rear_blocked) ++out.blocked;
    w.set_command(0, r.cmd);
    w.set_command(1, {0.0, 0.0});
    w.step(0.01);
    const double d = (w.pose(0).position() - behind.centre).norm();
    if (d < prev - 1e-12) out.distance_never_decreased = false;
    prev = d;
    if (!w.contacts().empty()) out.contact = true;
  }
  out.neighbour_in_view_at_end = in_view(ap, w.pose(0), robot_at(w.pose(1).position()));
  return out;
}

TEST(StrategyClosedLoop, RearFootprintRuleInTheKinematicWorld) {
  const RearRun run = run_rear(true);
  EXPECT_TRUE(run.distance_never_decreased);
  EXPECT_FALSE(run.contact);
  EXPECT_GT(run.blocked, 0);  // the rule fired
  // And the agent got out: the robot ahead left its cone by the in-place turn.
  EXPECT_FALSE(run.neighbour_in_view_at_end);
  // Without the rear readings the same agent backs towards the obstacle behind it.
  const RearRun blind = run_rear(false);
  EXPECT_FALSE(blind.distance_never_decreased);
  EXPECT_EQ(blind.blocked, 0);
}

// The wedge that held a robot in rear_blocked for 75 s: neighbours at both edges of its
// cone and one behind. Choosing the turn afresh each step flips it, since the turn makes the
// other edge's neighbour the nearer; the committed turn sweeps both out of the cone.
TEST(StrategyClosedLoop, AWedgedRobotLeavesWithinSeconds) {
  AvoidanceParams ap = paper_params();
  ap.alpha = 0.5235987755982988;
  const Pose start{0.0, 0.0, 0.0};
  const Neighbour left = robot_at(at_bearing(start, 4.0, 0.515));
  Neighbour right = robot_at(at_bearing(start, 4.2, -0.497));
  right.id = 1;
  const std::vector<RearReading> behind = rear_fan(ap.alpha, 16, 3.5);
  Pose q = start;
  int turn = 0, sign_changes = 0;
  double last_omega = 0.0, left_at = -1.0;
  for (int k = 0; k < 500 && left_at < 0.0; ++k) {
    const StrategyResult r =
        switching_strategy(ap, q, kNominal, {left, right}, behind, kTurn, turn);
    turn = r.which == StrategyCase::rear_blocked ? r.turn : 0;
    if (r.which == StrategyCase::coverage) left_at = k * 0.01;
    if (r.which == StrategyCase::rear_blocked) {
      if (r.cmd.omega * last_omega < 0.0) ++sign_changes;
      last_omega = r.cmd.omega;
    }
    q = integrate_unicycle(q, r.cmd, 0.01);
  }
  ASSERT_GE(left_at, 0.0);
  EXPECT_LT(left_at, 2.0);  // about (0.52 + 0.5236) rad at 1 rad/s
  EXPECT_EQ(sign_changes, 0);
  // Without the commitment the same wedge holds it: the direction flips and it stays.
  q = start;
  bool stayed = true;
  for (int k = 0; k < 500; ++k) {
    const StrategyResult r = switching_strategy(ap, q, kNominal, {left, right}, behind, kTurn, 0);
    stayed = stayed && r.which == StrategyCase::rear_blocked;
    q = integrate_unicycle(q, r.cmd, 0.01);
  }
  EXPECT_TRUE(stayed);
}

// The obstacles' surface rule: a robot may point its cone at an obstacle (it does not back
// away), comes no nearer than r to its surface, and slows only for the part of its speed
// that is towards the obstacle.
TEST(StrategyClosedLoop, SurfaceRuleApproachesToRAndKeepsTheConeOnTheObstacle) {
  AvoidanceParams ap = paper_params();
  ap.obstacles_as_neighbours = false;
  const Neighbour obs = obstacle_at({12.0, 0.0}, 1.0);
  for (double y0 : {0.0, 0.5, -1.0}) {
    Pose q{0.0, y0, 0.0};
    double dmin = std::numeric_limits<double>::infinity();
    bool backed = false, bound = false;
    for (int k = 0; k < 3000; ++k) {
      const StrategyResult r = switching_strategy(ap, q, {0.5, 0.0}, {obs}, {}, kTurn);
      EXPECT_EQ(r.which, StrategyCase::coverage);
      backed = backed || r.cmd.u < 0.0;
      bound = bound || r.obstacle_bound;
      q = integrate_unicycle(q, r.cmd, 0.01);
      dmin = std::min(dmin, (q.position() - obs.position).norm() - obs.radius);
    }
    EXPECT_GT(dmin, ap.r) << "y0 " << y0;
    EXPECT_LT(dmin, ap.r + 0.05) << "y0 " << y0;  // it came right up to r
    EXPECT_FALSE(backed) << "y0 " << y0;
    EXPECT_TRUE(bound) << "y0 " << y0;
  }
  // Driving past it sideways is not slowed; driving away is not either.
  bool bound = false;
  const Pose side{9.0, -4.5, 0.0};
  EXPECT_EQ(obstacle_speed_bound(ap, side, 0.5, {obs}, bound), 0.5);
  EXPECT_FALSE(bound);
  const Pose away{8.0, 0.0, kPi};  // at r from the surface
  EXPECT_EQ(obstacle_speed_bound(ap, away, 0.5, {obs}, bound), 0.5);
  // Backing towards it at r is cut as driving forwards is.
  EXPECT_EQ(obstacle_speed_bound(ap, away, -0.5, {obs}, bound), 0.0);
  EXPECT_TRUE(bound);
}

}  // namespace
}  // namespace covsim
