// The lawnmower baseline: the sweep's spacing and speed against the sensing function, the plan
// over the boustrophedon cells and its headlands, the shares, and the controller tracking them.
#include "covsim/core/lawnmower.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "covsim/core/team.hpp"
#include "covsim/core/unicycle.hpp"

namespace covsim {
namespace {

LawnmowerParams params(const Domain& d, const std::vector<Obstacle>& obstacles = {}) {
  LawnmowerParams p;
  p.domain = d;
  p.obstacles = obstacles;
  p.body_radius = 0.333;
  return p;
}

// The least distance from c to the segment ab.
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((c - a).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
  return (a + t * ab - c).norm();
}

// Drives the controller's robots as exact unicycles (no neighbours, no rear readings) for up to
// `duration` s or until `each`, called after every step with the poses, says stop.
template <class Each>
std::vector<Pose> drive(LawnmowerController& c, std::vector<Pose> poses, double dt, double duration,
                        Each each) {
  const std::vector<Neighbour> none;
  const std::vector<RearReading> rear;
  for (double t = 0.0; t < duration; t += dt) {
    TeamView team;
    team.t = t;
    team.dt = dt;
    team.poses = &poses;
    c.begin_step(team);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      RobotView v;
      v.id = i;
      v.t = t;
      v.dt = dt;
      v.pose = poses[i];
      v.neighbours = &none;
      v.rear = &rear;
      const ControlOutput out = c.command(v);
      poses[i] = integrate_unicycle(poses[i], out.cmd, dt);
    }
    if (each(poses)) break;
  }
  return poses;
}

// One straight pass at the designed speed, integrated in time the way the coverage map is
// (Q += S dt at fixed points), deposits at least C* at every offset within half the spacing.
TEST(Lawnmower, OnePassAtTheSweepSpeedCoversHalfASpacingEitherSide) {
  const SensingParams sp;
  const double c_star = 0.7;
  const SweepDesign d = sweep_design(sp, c_star, 1.1, 1.0);
  ASSERT_GT(d.lane_spacing, 0.5);
  ASSERT_GT(d.sweep_speed, 0.1);
  const double dt = 0.002;
  std::vector<double> offsets;
  for (int j = 0; j <= 40; ++j) offsets.push_back(-0.5 * d.lane_spacing + d.lane_spacing * j / 40);
  std::vector<double> q(offsets.size(), 0.0);
  for (Pose r{-2.0, 0.0, 0.0}; r.x < 2.0 * sp.R + 2.0; r.x += d.sweep_speed * dt) {
    for (std::size_t j = 0; j < offsets.size(); ++j)
      q[j] += sensing(sp, r, Eigen::Vector2d(sp.R + 1.0, offsets[j])) * dt;
  }
  for (std::size_t j = 0; j < offsets.size(); ++j) EXPECT_GE(q[j], c_star) << "y " << offsets[j];
  // Not needlessly slow: the worst-placed cells get about margin x C*, not much more.
  EXPECT_LT(std::min(q.front(), q.back()), 1.2 * c_star);
}

// No other spacing sweeps faster, and a low cruise speed caps the sweep speed.
TEST(Lawnmower, TheDesignMaximisesTheSweptAreaRate) {
  const SensingParams sp;
  const SweepDesign d = sweep_design(sp, 0.7, 1.1, 1.0);
  for (double f : {0.5, 0.8, 0.9, 1.1, 1.25, 1.5}) {
    const double w = f * d.lane_spacing;
    EXPECT_LE(w * sweep_speed(sp, 0.5 * w, 0.7, 1.1, 1.0), d.lane_spacing * d.sweep_speed + 1e-9)
        << "w " << w;
  }
  const SweepDesign slow = sweep_design(sp, 0.7, 1.1, 0.3);
  EXPECT_LE(slow.sweep_speed, 0.3);
  EXPECT_GT(slow.sweep_speed, 0.29);
  EXPECT_GT(slow.lane_spacing, d.lane_spacing);  // slower, so it can afford wider lanes
}

// The lanes' passes (two points) and the headlands of a plan, by their shape.
struct Passes {
  std::vector<std::vector<PathPoint>> lanes, loops;
};
Passes by_shape(const LawnmowerPlan& plan) {
  Passes out;
  for (const auto& pass : plan.passes) (pass.size() == 2 ? out.lanes : out.loops).push_back(pass);
  return out;
}

double swept_length(const std::vector<PathPoint>& path) {
  double len = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k)
    if (path[k].sweep) len += (path[k].p - path[k - 1].p).norm();
  return len;
}

// The paper's scene (25 x 25 m, obstacles at (11, 15) and (15, 5), clearance 3.5 m, 5 robots).
LawnmowerParams paper_scene() {
  LawnmowerParams p =
      params(Domain{0.0, 0.0, 25.0, 25.0},
             {{Eigen::Vector2d(11.0, 15.0), 1.0, 1.0}, {Eigen::Vector2d(15.0, 5.0), 1.0, 1.0}});
  p.body_radius = 0.4;
  p.obstacle_clearance = 3.5;
  return p;
}

// No pass enters an inflated obstacle or comes nearer D's edge than the body's clearance, on
// the paper's scene and on one where obstacles overlap and cross D's edge.
TEST(Lawnmower, PassesNeverEnterAnInflatedObstacle) {
  LawnmowerParams crowded =
      params(Domain{0.0, 0.0, 30.0, 18.0}, {{Eigen::Vector2d(9.0, 9.0), 1.0, 1.0},
                                            {Eigen::Vector2d(12.0, 10.0), 0.8, 1.0},
                                            {Eigen::Vector2d(24.0, 1.0), 1.5, 1.0}});
  crowded.obstacle_clearance = 2.0;
  for (const LawnmowerParams& p : {paper_scene(), crowded}) {
    const LawnmowerPlan plan = plan_lawnmower(p);
    ASSERT_FALSE(plan.passes.empty());
    const double wall = p.body_radius + 0.25;
    for (const auto& pass : plan.passes) {
      ASSERT_GE(pass.size(), 2u);
      EXPECT_FALSE(pass.front().sweep);
      for (std::size_t k = 0; k < pass.size(); ++k) {
        const Eigen::Vector2d q = pass[k].p;
        EXPECT_GE(q.x(), p.domain.xmin + wall - 1e-9);
        EXPECT_LE(q.x(), p.domain.xmax - wall + 1e-9);
        EXPECT_GE(q.y(), p.domain.ymin + wall - 1e-9);
        EXPECT_LE(q.y(), p.domain.ymax - wall + 1e-9);
        if (k == 0) continue;
        EXPECT_TRUE(pass[k].sweep);
        for (const Obstacle& o : p.obstacles)
          EXPECT_GE(segment_distance(pass[k - 1].p, q, o.centre),
                    o.radius + p.obstacle_clearance - 1e-6)
              << "segment to " << q.transpose();
      }
    }
  }
}

// On the paper's scene the lanes run along x (the slice sweeps along y, over square D), and
// those that meet an obstacle end on its inflated circle instead of going round it: the lanes
// at the obstacles' heights come in two pieces, one either side.
TEST(Lawnmower, LanesEndAtTheInflatedObstacles) {
  const LawnmowerParams p = paper_scene();
  const LawnmowerPlan plan = plan_lawnmower(p);
  ASSERT_TRUE(plan.lanes_along_x);
  const Passes passes = by_shape(plan);
  int ends_on_a_circle = 0;
  for (const auto& lane : passes.lanes) {
    EXPECT_DOUBLE_EQ(lane[0].p.y(), lane[1].p.y());
    for (const PathPoint& q : lane)
      for (const Obstacle& o : p.obstacles)
        if (std::abs((q.p - o.centre).norm() - o.radius - p.obstacle_clearance) < 1e-9)
          ++ends_on_a_circle;
  }
  EXPECT_GE(ends_on_a_circle, 16);
  for (const Obstacle& o : p.obstacles) {
    std::vector<double> at_height;  // the lanes' x extents at about the obstacle's y
    for (const auto& lane : passes.lanes)
      if (std::abs(lane[0].p.y() - o.centre.y()) < 0.5 * plan.design.lane_spacing)
        at_height.push_back(std::min(lane[0].p.x(), lane[1].p.x()));
    EXPECT_EQ(at_height.size(), 2u) << "obstacle at " << o.centre.transpose();
  }
  // Lanes no farther apart than the design, which makes one pass cover half a spacing aside.
  std::vector<double> ys;
  for (const auto& lane : passes.lanes) ys.push_back(lane[0].p.y());
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  for (std::size_t k = 1; k < ys.size(); ++k)
    EXPECT_LE(ys[k] - ys[k - 1], plan.design.lane_spacing + 1e-9);
}

// With one obstacle in the open: a headland along D's edges, 0.45 spacings in (it sees D's
// edge and the lanes' starts), and one round the obstacle on its inflated circle, both closed
// (their end sees their start); the first before every lane, the second before the lanes of the
// cells beside the obstacle.
TEST(Lawnmower, HeadlandsCloseAlongTheEdgesAndRoundEachObstacle) {
  const LawnmowerParams p =
      params(Domain{0.0, 0.0, 30.0, 20.0}, {{Eigen::Vector2d(15.0, 10.0), 1.0, 1.0}});
  const LawnmowerPlan plan = plan_lawnmower(p);
  const Passes passes = by_shape(plan);
  ASSERT_EQ(passes.loops.size(), 2u);
  const auto& edge = plan.passes.front();
  ASSERT_EQ(edge.size(), passes.loops[0].size());
  EXPECT_EQ(edge.front().p, edge.back().p);
  const double inset = std::max(p.body_radius + 0.25, 0.45 * plan.design.lane_spacing);
  for (const PathPoint& q : edge) {
    const double to_edge = std::min({q.p.x(), 30.0 - q.p.x(), q.p.y(), 20.0 - q.p.y()});
    EXPECT_NEAR(to_edge, inset, 1e-9);
  }
  const auto& round = passes.loops[1];
  EXPECT_EQ(round.front().p, round.back().p);
  const double reach = 1.0 + p.obstacle_clearance;
  for (const PathPoint& q : round) {
    EXPECT_GE((q.p - p.obstacles[0].centre).norm(), reach);
    EXPECT_LE((q.p - p.obstacles[0].centre).norm(), reach * 1.01);
  }
  EXPECT_EQ(plan.passes.size(), 2 + passes.lanes.size());
}

// The shares have equal swept lengths that add up to the plan's, each starts with a transit,
// and they follow one another along the plan: each share ends where the next one starts.
TEST(Lawnmower, SharesSplitThePlanInEqualLengths) {
  const LawnmowerPlan plan = plan_lawnmower(paper_scene());
  double total = 0.0;
  for (const auto& pass : plan.passes) total += swept_length(pass);
  for (std::size_t n : {1u, 2u, 5u, 7u}) {
    const auto shares = split_passes(plan.passes, n);
    ASSERT_EQ(shares.size(), n);
    double sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      ASSERT_GE(shares[k].size(), 2u);
      EXPECT_FALSE(shares[k].front().sweep);
      EXPECT_NEAR(swept_length(shares[k]), total / static_cast<double>(n), 1e-6)
          << n << " robots, share " << k;
      sum += swept_length(shares[k]);
      if (k + 1 < n) {
        EXPECT_LT((shares[k].back().p - shares[k + 1].front().p).norm(), 1e-9);
      }
    }
    EXPECT_NEAR(sum, total, 1e-6);
  }
}

// A kinematic unicycle under the controller reaches every point of its path in order (a pass's
// ends and corners within the arrival tolerance, the headland's points within 0.75 m: the
// carrot cuts its chords), transits at the cruise speed and sweeps no faster than the sweep
// speed; done, with no map to complete against, it stops and stays.
TEST(Lawnmower, ControllerVisitsEveryPointInOrderAndStops) {
  const std::vector<Obstacle> obstacles = {{Eigen::Vector2d(12.0, 7.0), 0.6, 1.0}};
  LawnmowerParams p = params(Domain{0.0, 0.0, 24.0, 16.0}, obstacles);
  p.obstacle_clearance = 2.0;
  LawnmowerController c(p, 1);
  const double dt = 0.01;
  std::vector<Pose> poses = {{3.0, 3.0, 1.0}};
  const std::vector<Neighbour> none;
  const std::vector<RearReading> rear;
  std::size_t seen = 0;
  bool done = false;
  double done_at = -1.0;
  Pose done_pose;
  for (double t = 0.0; t < 900.0 && (done_at < 0.0 || t < done_at + 5.0); t += dt) {
    TeamView team;
    team.poses = &poses;
    c.begin_step(team);
    RobotView v;
    v.t = t;
    v.dt = dt;
    v.pose = poses[0];
    v.neighbours = &none;
    v.rear = &rear;
    const ControlOutput out = c.command(v);
    const std::vector<PathPoint>& path = c.path(0);
    // Every point passed since the last step was passed here, in order.
    for (; seen < c.next_point(0); ++seen) {
      const bool to_reach = seen + 1 == path.size() || !path[seen + 1].sweep || !path[seen].sweep;
      EXPECT_LE((path[seen].p - poses[0].position()).norm(), to_reach ? p.arrive_tolerance : 0.75)
          << "point " << seen << " at t " << t;
    }
    if (c.next_point(0) < path.size()) {
      ASSERT_TRUE(out.waypoint);
      EXPECT_EQ(*out.waypoint, path[c.next_point(0)].p);
      const bool sweeping = path[c.next_point(0)].sweep;
      EXPECT_EQ(out.mode, sweeping ? AgentMode::coverage : AgentMode::to_waypoint);
      EXPECT_LE(out.cmd.u, (sweeping ? c.plan().design.sweep_speed : p.cruise_speed) + 1e-12);
      EXPECT_GE(out.cmd.u, 0.0);
    } else {
      if (!done) done_pose = poses[0];
      if (!done) done_at = t;
      done = true;
      EXPECT_EQ(out.cmd.u, 0.0);
      EXPECT_EQ(out.cmd.omega, 0.0);
      EXPECT_FALSE(out.waypoint);
      ASSERT_NE(out.label, nullptr);
      EXPECT_STREQ(out.label, "done");
    }
    poses[0] = integrate_unicycle(poses[0], out.cmd, dt);
  }
  ASSERT_TRUE(done);
  EXPECT_EQ(seen, c.path(0).size());
  EXPECT_EQ(poses[0].x, done_pose.x);
  EXPECT_EQ(poses[0].y, done_pose.y);
}

// A robot in the cone within R_d makes it back away (the switching strategy); an obstacle
// there does not (the plan keeps its clearance), nor a robot of higher id.
TEST(Lawnmower, OnlyRobotsOfLowerIdInTheConeCallForTheStrategy) {
  LawnmowerParams p = params(Domain{0.0, 0.0, 20.0, 20.0});
  LawnmowerController c(p, 2);
  const std::vector<Pose> starts = {{1.0, 1.0, 0.0}, {1.0, 15.0, 0.0}};
  const std::vector<RearReading> rear;
  // Robot 1 on its path, on a sweep segment's first half, heading along it.
  auto run = [&](const std::vector<Neighbour>& n) {
    LawnmowerController fresh(p, 2);
    std::vector<Pose> poses = starts;
    TeamView team;
    team.poses = &poses;
    fresh.begin_step(team);
    const std::vector<PathPoint>& path = fresh.path(1);
    const Eigen::Vector2d a = path[0].p, b = path[1].p;
    const Eigen::Vector2d dir = (b - a).normalized();
    RobotView v;
    v.id = 1;
    v.pose = poses[1];
    v.neighbours = &n;
    v.rear = &rear;
    for (int k = 0; k < 4000 && fresh.next_point(1) == 0; ++k) {
      const ControlOutput o = fresh.command(v);
      v.pose = integrate_unicycle(v.pose, o.cmd, 0.01);
    }
    v.pose = {a.x() + 0.3 * dir.x(), a.y() + 0.3 * dir.y(), std::atan2(dir.y(), dir.x())};
    return std::make_pair(fresh.command(v), v.pose);
  };
  const auto [free, q] = run({});
  EXPECT_EQ(free.strategy, StrategyCase::coverage);
  EXPECT_GT(free.cmd.u, 0.0);
  Neighbour robot;
  robot.position = q.position() + 2.0 * Eigen::Vector2d(std::cos(q.theta), std::sin(q.theta));
  robot.id = 0;
  Neighbour obstacle = robot;
  obstacle.is_obstacle = true;
  obstacle.radius = 0.5;
  Neighbour junior = robot;
  junior.id = 2;
  const ControlOutput met = run({robot}).first;
  EXPECT_NE(met.strategy, StrategyCase::coverage);
  EXPECT_LT(met.cmd.u, 0.0);
  for (const Neighbour& n : {obstacle, junior}) {
    const ControlOutput ignored = run({n}).first;
    EXPECT_EQ(ignored.strategy, StrategyCase::coverage);
    EXPECT_EQ(ignored.cmd.u, free.cmd.u);
    EXPECT_EQ(ignored.cmd.omega, free.cmd.omega);
  }
}

// Each share goes to a robot that starts near it (the least longest transit), and the same
// inputs give the same paths.
TEST(Lawnmower, SharesGoToTheNearestRobotsDeterministically) {
  const LawnmowerParams p = params(Domain{0.0, 0.0, 30.0, 20.0});
  const LawnmowerPlan plan = plan_lawnmower(p);
  const auto shares = split_passes(plan.passes, 3);
  // Each robot starts on another share's start, in an order the shares do not follow.
  std::vector<Pose> poses;
  for (std::size_t k : {2u, 0u, 1u}) poses.push_back({shares[k][0].p.x(), shares[k][0].p.y(), 0.0});
  LawnmowerController a(p, 3), b(p, 3);
  TeamView team;
  team.poses = &poses;
  a.begin_step(team);
  b.begin_step(team);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.path(i).front().p, poses[i].position()) << "robot " << i;
    ASSERT_EQ(a.path(i).size(), b.path(i).size());
    for (std::size_t k = 0; k < a.path(i).size(); ++k) EXPECT_EQ(a.path(i)[k].p, b.path(i)[k].p);
  }
}

// On the paper's scene every robot's share is done (each point passed in order, as exact
// unicycles with no neighbours), in well under the run's 600 s.
TEST(Lawnmower, PaperSceneEveryRobotFinishesItsShare) {
  const LawnmowerParams p = paper_scene();
  LawnmowerController c(p, 5);
  const std::vector<Pose> start = {{4.08, 4.14, 0.31},
                                   {18.23, 11.54, 1.22},
                                   {2.59, 16.98, -0.93},
                                   {10.16, 5.38, -0.61},
                                   {7.52, 21.36, 1.50}};
  double t = 0.0;
  const double dt = 0.02;
  drive(c, start, dt, 400.0, [&](const std::vector<Pose>&) {
    t += dt;
    for (std::size_t i = 0; i < start.size(); ++i)
      if (c.next_point(i) < c.path(i).size()) return false;
    return true;
  });
  for (std::size_t i = 0; i < start.size(); ++i)
    EXPECT_EQ(c.next_point(i), c.path(i).size()) << "robot " << i << " at t " << t;
  EXPECT_LT(t, 200.0);
  RecordProperty("paper_scene_plan_done_s", std::to_string(t));
}

// End to end in core, the completion phase included: the team's maps under the controller of
// one and of two robots on a 20 x 20 m domain with an obstacle, the supervisor's waypoints
// fed from the global map as the simulation feeds them. By the end of the plan most is covered;
// the completion phase brings E to 0.1 %.
TEST(Lawnmower, ThePlanAndItsCompletionCoverASmallDomain) {
  const Domain d{0.0, 0.0, 20.0, 20.0};
  const std::vector<Obstacle> obstacles = {{Eigen::Vector2d(9.0, 11.0), 0.8, 1.0}};
  LawnmowerParams p = params(d, obstacles);
  p.obstacle_clearance = 2.0;
  p.completion.obstacle_clearance = 2.0;
  const Grid g = make_grid(d, 0.1);
  for (const std::vector<Pose>& start : {std::vector<Pose>{{2.0, 2.0, 0.0}},
                                         std::vector<Pose>{{2.0, 3.0, 0.0}, {18.0, 17.0, 3.0}}}) {
    LawnmowerController c(p, start.size());
    CoverageParams cp;
    cp.c_star = p.c_star;
    CoverageTeam team(g, obstacles, start.size(), p.sensing, cp, LawMap::own);
    std::vector<Pose> poses = start;
    const std::vector<Neighbour> none;
    const std::vector<RearReading> rear;
    const double dt = 0.02;
    double t_plan = -1.0, t_done = -1.0, e_plan = 1.0;
    std::vector<std::int64_t> before(start.size(), 0);
    for (double t = 0.0; t < 1200.0 && t_done < 0.0; t += dt) {
      // In the simulation's order: coverage over the step, then the team's view, then commands.
      team.step(poses, dt, 1);
      std::vector<bool> touches(poses.size()), progressing(poses.size());
      for (std::size_t i = 0; i < poses.size(); ++i) {
        const std::int64_t count = team.uncovered_in_footprint(i);
        touches[i] = count > 0;
        progressing[i] = count < before[i];
        before[i] = count;
      }
      TeamView view;
      view.t = t;
      view.dt = dt;
      view.poses = &poses;
      view.global = &team.global_map();
      view.obstacles = &obstacles;
      view.touches = &touches;
      view.progressing = &progressing;
      c.begin_step(view);
      for (std::size_t i = 0; i < poses.size(); ++i) {
        RobotView v;
        v.id = i;
        v.t = t;
        v.dt = dt;
        v.pose = poses[i];
        v.neighbours = &none;
        v.rear = &rear;
        poses[i] = integrate_unicycle(poses[i], c.command(v).cmd, dt);
      }
      bool all = true;
      for (std::size_t i = 0; i < poses.size(); ++i)
        all = all && c.next_point(i) == c.path(i).size();
      if (all && t_plan < 0.0) {
        t_plan = t;
        e_plan = team.global_map().uncovered_fraction();
      }
      if (team.global_map().uncovered_fraction() <= 0.001) t_done = t;
    }
    // The completion may finish a share before its own robot does.
    EXPECT_TRUE(t_plan < 0.0 || e_plan < 0.05) << start.size() << " robots, E " << e_plan;
    EXPECT_GT(t_done, 0.0) << start.size() << " robots, E "
                           << team.global_map().uncovered_fraction();
    RecordProperty("robots_" + std::to_string(start.size()) + "_plan_s", std::to_string(t_plan));
    RecordProperty("robots_" + std::to_string(start.size()) + "_plan_E", std::to_string(e_plan));
    RecordProperty("robots_" + std::to_string(start.size()) + "_E_0.1%_s", std::to_string(t_done));
  }
}

}  // namespace
}  // namespace covsim
