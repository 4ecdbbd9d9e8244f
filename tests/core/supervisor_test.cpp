// The supervisor (spec section 5): stall detection, waypoint choice, the go-to-goal leg,
// the in-place turn, giving up, and the deterministic random fallback.
#include "covsim/core/supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "covsim/core/unicycle.hpp"
#include "covsim/core/visibility.hpp"
#include "covsim/world/kinematic_world.hpp"

namespace covsim {
namespace {

constexpr double kDt = 0.01;

// A 10 x 10 m domain at h = 0.1 with one obstacle; by default cells with x < 4 covered
// (Q = 1 > C*), otherwise the given column ranges [ix0, ix1).
struct Rig {
  Grid g = make_grid(Domain{0.0, 0.0, 10.0, 10.0}, 0.1);
  std::vector<Obstacle> obstacles = {{Eigen::Vector2d(4.5, 5.0), 0.5, 1.0}};
  CoverageMap map{g, std::make_shared<const std::vector<std::uint8_t>>(domain_mask(g, obstacles)),
                  0.7};

  explicit Rig(const std::vector<std::pair<int, int>>& covered = {{0, 40}}) {
    for (const auto& [ix0, ix1] : covered) cover_columns(ix0, ix1);
  }

  // Deposits Q += 1 on columns [ix0, ix1) of every row, by a hand-built footprint patch.
  void cover_columns(int ix0, int ix1) { cover_rect(ix0, ix1, 0, g.ny); }

  // Deposits Q += 1 on the cells [ix0, ix1) x [iy0, iy1).
  void cover_rect(int ix0, int ix1, int iy0, int iy1) {
    FootprintPatch p;
    for (int iy = iy0; iy < iy1; ++iy) {
      p.iy.push_back(iy);
      p.ix0.push_back(ix0);
      p.count.push_back(ix1 - ix0);
      p.offset.push_back(static_cast<int>(p.dq.size()));
      for (int ix = ix0; ix < ix1; ++ix) p.dq.push_back(1.0f);
    }
    map.deposit(p);
  }

  bool uncovered(const Eigen::Vector2d& p) const {
    const int ix = static_cast<int>(std::floor((p.x() - g.xmin) / g.h));
    const int iy = static_cast<int>(std::floor((p.y() - g.ymin) / g.h));
    if (ix < 0 || iy < 0 || ix >= g.nx || iy >= g.ny) return false;
    return map.mask()[g.index(ix, iy)] && map.at(ix, iy) < 0.7f;
  }
};

// The paper's supervisor: waypoints at the uncovered points, the team's stall test alone,
// the regions of the first wave. The project's additions have their own tests below.
SupervisorParams params(double window = 2.0) {
  SupervisorParams p;
  p.window = window;
  p.standoff = 0.0;
  p.edge_clearance = 0.0;
  p.send_idle_robots = false;
  p.min_region_area = 0.25;
  p.obstacle_clearance = 2.0;
  p.waypoint_separation = 3.0;
  return p;
}

// Calls update every kDt from step k0 until pred() holds or t reaches t_end; returns the time
// of the last update.
template <class Pred>
double run_until(Supervisor& s, const Rig& rig, const std::vector<Pose>& poses,
                 const std::vector<bool>& touches, int& k, double t_end, Pred pred) {
  double t = k * kDt;
  for (; t <= t_end + 1e-9; ++k, t = k * kDt) {
    s.update(t, rig.map, poses, rig.obstacles, touches);
    if (pred()) {
      ++k;
      return t;
    }
  }
  return t;
}

const std::vector<Pose> kPoses = {{1.0, 5.0, 0.0}, {1.0, 5.3, 0.0}, {2.0, 8.5, 0.0}};

TEST(SupervisorStall, ActivatesAfterTheWindowAndNotBefore) {
  const Rig rig;
  ASSERT_GT(rig.map.uncovered_fraction(), 0.0);
  for (double window : {2.0, 10.0}) {
    Supervisor s(params(window), kPoses.size(), 1);
    const std::vector<bool> touches(kPoses.size(), false);
    int k = 0;
    double t_act = -1.0;
    for (; k * kDt <= window + 1.0; ++k) {
      const double t = k * kDt;
      s.update(t, rig.map, kPoses, rig.obstacles, touches);
      if (s.activations() > 0) {
        t_act = t;
        break;
      }
      for (std::size_t i = 0; i < kPoses.size(); ++i) {
        ASSERT_EQ(s.mode(i), AgentMode::coverage);
        ASSERT_FALSE(s.waypoint(i).has_value());
      }
    }
    EXPECT_GE(t_act, window - 1e-9) << "window " << window;
    EXPECT_LE(t_act, window + kDt + 1e-9) << "window " << window;
    ASSERT_TRUE(s.first_stall_time().has_value());
    EXPECT_DOUBLE_EQ(*s.first_stall_time(), t_act);
    EXPECT_DOUBLE_EQ(s.uncovered_at_first_stall(), rig.map.uncovered_fraction());
    for (std::size_t i = 0; i < kPoses.size(); ++i) EXPECT_EQ(s.mode(i), AgentMode::to_waypoint);
    ASSERT_FALSE(s.events().empty());
    EXPECT_EQ(s.events().front().kind, SupervisorEvent::Kind::activated);
    EXPECT_EQ(s.events().front().agent, -1);
  }
}

TEST(SupervisorStall, NoActivationWhileEKeepsFalling) {
  Rig rig;
  Supervisor s(params(2.0), kPoses.size(), 1);
  const std::vector<bool> touches(kPoses.size(), false);
  // One more column covered every 0.1 s until t = 3 (|dE/dt| ~ 0.1/s), then nothing.
  int next_col = 40;
  double t_act = -1.0;
  for (int k = 0; k * kDt <= 8.0; ++k) {
    const double t = k * kDt;
    if (t < 3.0 - 1e-9 && k % 10 == 0) {
      rig.cover_columns(next_col, next_col + 1);
      ++next_col;
    }
    s.update(t, rig.map, kPoses, rig.obstacles, touches);
    if (s.activations() > 0) {
      t_act = t;
      break;
    }
  }
  ASSERT_GT(next_col, 60);
  // The last change was at t = 2.9; the window's rate test fires about one window later.
  EXPECT_GT(t_act, 2.9 + 2.0 - 0.15);
  EXPECT_LT(t_act, 2.9 + 2.0 + 0.15);
}

TEST(SupervisorStall, NoActivationWhenEverythingIsCovered) {
  Rig rig;
  rig.cover_columns(40, 100);
  ASSERT_EQ(rig.map.uncovered_fraction(), 0.0);
  Supervisor s(params(1.0), kPoses.size(), 1);
  const std::vector<bool> touches(kPoses.size(), false);
  for (int k = 0; k * kDt <= 3.0; ++k) s.update(k * kDt, rig.map, kPoses, rig.obstacles, touches);
  EXPECT_EQ(s.activations(), 0);
  EXPECT_FALSE(s.first_stall_time().has_value());
}

// Only a speck below min_region_area is left: E > 0 stalls, but no trip is worth it, so the
// supervisor sends nobody and does not count an activation.
TEST(SupervisorStall, SpecksAreVisitedLast) {
  // All covered but a 2 x 2-cell speck (0.04 m^2, below min_region_area) at (7.1, 5.1): with
  // nothing larger left, the stall sends a robot to it, so that E reaches 0.
  Rig speck(std::vector<std::pair<int, int>>{});
  speck.cover_rect(0, 100, 0, 50);
  speck.cover_rect(0, 100, 52, 100);
  speck.cover_rect(0, 70, 50, 52);
  speck.cover_rect(72, 100, 50, 52);
  ASSERT_GT(speck.map.uncovered_fraction(), 0.0);
  Supervisor s(params(1.0), kPoses.size(), 1);
  const std::vector<bool> touches(kPoses.size(), false);
  int k = 0;
  run_until(s, speck, kPoses, touches, k, 5.0, [&] { return s.activations() > 0; });
  ASSERT_EQ(s.activations(), 1);
  int sent = 0;
  for (std::size_t i = 0; i < kPoses.size(); ++i) {
    if (s.mode(i) != AgentMode::to_waypoint) continue;
    ++sent;
    EXPECT_NEAR((*s.waypoint(i) - Eigen::Vector2d(7.1, 5.1)).norm(), 0.0, 0.15) << i;
  }
  EXPECT_GE(sent, 1);

  // A region of min_region_area or more is served first, though the speck is nearer.
  Rig both(std::vector<std::pair<int, int>>{});
  both.cover_rect(0, 100, 0, 50);
  both.cover_rect(0, 100, 52, 90);
  both.cover_rect(0, 20, 50, 52);
  both.cover_rect(22, 100, 50, 52);
  both.cover_rect(0, 40, 90, 100);  // left uncovered: [4, 10] x [9, 10], 6 m^2
  Supervisor t(params(1.0), 1, 1);
  const std::vector<Pose> one = {{1.0, 5.0, 0.0}};
  int j = 0;
  run_until(t, both, one, {false}, j, 5.0, [&] { return t.activations() > 0; });
  ASSERT_EQ(t.mode(0), AgentMode::to_waypoint);
  EXPECT_GT(t.waypoint(0)->y(), 9.0);
}

TEST(SupervisorStall, DisabledOnlyWatches) {
  const Rig rig;
  SupervisorParams p = params(2.0);
  p.enabled = false;
  Supervisor s(p, kPoses.size(), 1);
  const std::vector<bool> touches(kPoses.size(), false);
  for (int k = 0; k * kDt <= 7.0; ++k) {
    s.update(k * kDt, rig.map, kPoses, rig.obstacles, touches);
    for (std::size_t i = 0; i < kPoses.size(); ++i) ASSERT_EQ(s.mode(i), AgentMode::coverage);
  }
  EXPECT_EQ(s.activations(), 0);
  ASSERT_TRUE(s.first_stall_time().has_value());
  EXPECT_NEAR(*s.first_stall_time(), 2.0, kDt + 1e-9);
  EXPECT_DOUBLE_EQ(s.uncovered_at_first_stall(), rig.map.uncovered_fraction());
  EXPECT_TRUE(s.events().empty());
}

// Brute force: agents in index order each take the closest uncovered cell centre of D that
// keeps obstacle_clearance from every obstacle surface and waypoint_separation from the
// waypoints already taken. (The scenes it is used on have no uncovered region smaller than
// min_region_area.)
std::vector<Eigen::Vector2d> brute_force_waypoints(const Rig& rig, const SupervisorParams& p,
                                                   const std::vector<Pose>& poses) {
  std::vector<Eigen::Vector2d> taken;
  for (const Pose& q : poses) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d best_p = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    for (int iy = 0; iy < rig.g.ny; ++iy) {
      for (int ix = 0; ix < rig.g.nx; ++ix) {
        if (!rig.map.mask()[rig.g.index(ix, iy)] || rig.map.at(ix, iy) >= 0.7f) continue;
        const Eigen::Vector2d c(rig.g.centre_x(ix), rig.g.centre_y(iy));
        bool ok = true;
        for (const Obstacle& o : rig.obstacles)
          ok = ok && (c - o.centre).norm() - o.radius >= p.obstacle_clearance;
        for (const Eigen::Vector2d& w : taken) ok = ok && (c - w).norm() >= p.waypoint_separation;
        const double d = (c - q.position()).norm();
        if (ok && d < best) {
          best = d;
          best_p = c;
        }
      }
    }
    taken.push_back(best_p);
  }
  return taken;
}

TEST(SupervisorWaypoints, ClosestFeasibleUncoveredCellCentres) {
  const Rig rig;
  const SupervisorParams p = params(2.0);
  Supervisor s(p, kPoses.size(), 1);
  const std::vector<bool> touches(kPoses.size(), false);
  int k = 0;
  run_until(s, rig, kPoses, touches, k, 5.0, [&] { return s.activations() > 0; });
  ASSERT_EQ(s.activations(), 1);
  const std::vector<Eigen::Vector2d> ref = brute_force_waypoints(rig, p, kPoses);
  std::vector<Eigen::Vector2d> wps;
  for (std::size_t i = 0; i < kPoses.size(); ++i) {
    ASSERT_TRUE(s.waypoint(i).has_value()) << i;
    wps.push_back(*s.waypoint(i));
    EXPECT_NEAR((wps[i] - ref[i]).norm(), 0.0, 1e-9)
        << "agent " << i << ": " << wps[i].transpose() << " vs " << ref[i].transpose();
    EXPECT_TRUE(rig.uncovered(wps[i])) << i;
    for (const Obstacle& o : rig.obstacles)
      EXPECT_GE((wps[i] - o.centre).norm() - o.radius, p.obstacle_clearance);
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE((wps[i] - wps[j]).norm(), p.waypoint_separation) << i << " " << j;
  }
  // The constraints bind in this scene: agent 0's unconstrained closest uncovered cell (just
  // right of x = 4, beside the obstacle) is too near the obstacle, and agent 2's closest
  // uncovered cell on its own is too near agent 1's waypoint.
  const Eigen::Vector2d naive(4.05, 5.05);
  EXPECT_LT((naive - rig.obstacles[0].centre).norm() - rig.obstacles[0].radius,
            p.obstacle_clearance);
  EXPECT_GT((wps[0] - kPoses[0].position()).norm(), (naive - kPoses[0].position()).norm() + 0.5);
  const Eigen::Vector2d alone = brute_force_waypoints(rig, p, {kPoses[2]})[0];
  EXPECT_LT((alone - wps[1]).norm(), p.waypoint_separation);
  EXPECT_GT((wps[2] - kPoses[2].position()).norm(), (alone - kPoses[2].position()).norm() + 0.5);
  // Each agent's activation event names its waypoint.
  int named = 0;
  for (const SupervisorEvent& e : s.events()) {
    if (e.kind != SupervisorEvent::Kind::sent) continue;
    EXPECT_NEAR((e.waypoint - wps[static_cast<std::size_t>(e.agent)]).norm(), 0.0, 1e-12);
    EXPECT_FALSE(e.random_pick);
    ++named;
  }
  EXPECT_EQ(named, 3);
}

TEST(SupervisorWaypoints, IgnoresUncoveredSpecksBelowMinRegionArea) {
  // Covered x < 4 except two holes: A, 4 x 4 cells (0.16 m^2 < min_region_area 0.25) right
  // next to the agent, and B, 6 x 6 cells (0.36 m^2) a little farther.
  Rig rig(std::vector<std::pair<int, int>>{});
  rig.cover_rect(0, 40, 0, 20);
  rig.cover_rect(0, 40, 26, 48);
  rig.cover_rect(0, 40, 52, 100);
  rig.cover_rect(0, 12, 48, 52);
  rig.cover_rect(16, 40, 48, 52);  // hole A: ix 12..15, iy 48..51
  rig.cover_rect(0, 25, 20, 26);
  rig.cover_rect(31, 40, 20, 26);            // hole B: ix 25..30, iy 20..25
  ASSERT_TRUE(rig.uncovered({1.25, 4.95}));  // in A
  ASSERT_TRUE(rig.uncovered({2.55, 2.55}));  // in B
  ASSERT_FALSE(rig.uncovered({2.0, 4.0}));
  ASSERT_GT(params().min_region_area, 0.16);
  ASSERT_LT(params().min_region_area, 0.36);
  const std::vector<Pose> poses = {{1.0, 5.0, 0.0}};
  Supervisor s(params(2.0), 1, 1);
  int k = 0;
  run_until(s, rig, poses, {false}, k, 5.0, [&] { return s.activations() > 0; });
  ASSERT_TRUE(s.waypoint(0).has_value());
  // B's cell nearest to the agent, not A's.
  EXPECT_NEAR((*s.waypoint(0) - Eigen::Vector2d(2.55, 2.55)).norm(), 0.0, 1e-9)
      << s.waypoint(0)->transpose();
}

// The rig's one agent, at (1, 5) facing +x, sent on a leg by its supervisor's activation.
struct OnALeg {
  Rig rig;
  std::vector<Pose> poses = {{1.0, 5.0, 0.0}};
  Supervisor s{params(2.0), 1, 1};
  OnALeg() {
    int k = 0;
    run_until(s, rig, poses, {false}, k, 5.0, [&] { return s.activations() > 0; });
  }
};

TEST(SupervisorLeg, CommandDrivesTowardTheWaypoint) {
  const OnALeg leg;
  const Supervisor& s = leg.s;
  const std::vector<Pose>& poses = leg.poses;
  ASSERT_EQ(s.mode(0), AgentMode::to_waypoint);
  const Eigen::Vector2d w = *s.waypoint(0);
  const Eigen::Vector2d p0 = poses[0].position();
  const double dir = std::atan2(w.y() - p0.y(), w.x() - p0.x());
  // Facing it: full cruise speed (far away), no turn.
  const Command ahead = s.leg_command(0, {p0.x(), p0.y(), dir});
  EXPECT_NEAR(ahead.u, 1.0, 1e-12);
  EXPECT_NEAR(ahead.omega, 0.0, 1e-12);
  // Waypoint 45 degrees to the left: slower, turning left; to the right: turning right.
  const Command left = s.leg_command(0, {p0.x(), p0.y(), dir - kPi / 4.0});
  EXPECT_GT(left.u, 0.0);
  EXPECT_LT(left.u, ahead.u);
  EXPECT_NEAR(left.omega, 2.0 * kPi / 4.0, 1e-12);
  const Command right = s.leg_command(0, {p0.x(), p0.y(), dir + kPi / 4.0});
  EXPECT_LT(right.omega, 0.0);
  // Behind: turn on the spot.
  const Command behind = s.leg_command(0, {p0.x(), p0.y(), dir + kPi});
  EXPECT_EQ(behind.u, 0.0);
  EXPECT_NEAR(std::abs(behind.omega), 2.0 * kPi, 1e-9);
  // Near the waypoint the speed falls to the remaining distance.
  const Eigen::Vector2d near = w - 0.2 * Eigen::Vector2d(std::cos(dir), std::sin(dir));
  EXPECT_NEAR(s.leg_command(0, {near.x(), near.y(), dir}).u, 0.2, 1e-9);
}

TEST(SupervisorLeg, InsideADetoursCircleTheLegSlidesRoundTheObstacle) {
  // A robot parked beside an obstacle, inside the circle via_point detours on: the detour's
  // point lies partly towards the obstacle, where the barrier (or the surface rule) holds a
  // robot r off it. The leg drops that part and goes round.
  const OnALeg leg;
  const Supervisor& s = leg.s;
  ASSERT_EQ(s.mode(0), AgentMode::to_waypoint);
  const Eigen::Vector2d p0 = leg.poses[0].position();
  const Eigen::Vector2d ahead = *s.waypoint(0) - p0;
  const double L = ahead.norm();
  ASSERT_GT(L, 3.1);
  ASSERT_LT(L, 8.0);
  const Eigen::Vector2d d = ahead / L;
  const Eigen::Vector2d lateral(-d.y(), d.x());
  // 0.25 L < clearance (2 m) from the robot's centre to its surface; the waypoint is beyond
  // the detour's circle.
  const Obstacle o{p0 + 0.3 * L * d + 0.1 * lateral, 0.05 * L, 1.0};
  const Eigen::Vector2d n = (o.centre - p0).normalized();
  const double theta = std::atan2(d.y(), d.x());
  const Eigen::Vector2d via = via_point(p0, *s.waypoint(0), {o}, 2.0);
  ASSERT_GT((via - p0).dot(n), 0.0);  // the detour alone aims partly at the obstacle
  const Command c = s.leg_command(0, {p0.x(), p0.y(), theta}, {o});
  const double aim = theta + c.omega / 2.0;  // go_to's heading gain in params()
  const Eigen::Vector2d way(std::cos(aim), std::sin(aim));
  EXPECT_NEAR(way.dot(n), 0.0, 1e-9);
  EXPECT_LT(c.omega, 0.0);  // away from the obstacle, which is on the left
}

TEST(SlideRound, DropsThePartTowardsCloseObstaclesAndKeepsTheLength) {
  const std::vector<Obstacle> obs = {{Eigen::Vector2d(2.0, 0.0), 1.0, 1.0}};
  // 1 m from the surface, within a 1.5 m clearance: the part towards it goes, the rest is
  // stretched back to the way's length.
  const Eigen::Vector2d slid = slide_round({0, 0}, {3.0, 4.0}, obs, 1.5);
  EXPECT_NEAR(slid.x(), 0.0, 1e-12);
  EXPECT_NEAR(slid.y(), 5.0, 1e-12);
  // Away from it, or beyond the clearance: untouched.
  EXPECT_EQ(slide_round({0, 0}, {-3.0, 4.0}, obs, 1.5), Eigen::Vector2d(-3.0, 4.0));
  EXPECT_EQ(slide_round({0, 0}, {3.0, 4.0}, obs, 0.9), Eigen::Vector2d(3.0, 4.0));
  // Straight at it: round it to the left.
  const Eigen::Vector2d left = slide_round({0, 0}, {2.0, 0.0}, obs, 1.5);
  EXPECT_NEAR(left.x(), 0.0, 1e-12);
  EXPECT_NEAR(left.y(), 2.0, 1e-12);
}

TEST(SupervisorLeg, ArriveTurnResume) {
  const Rig rig;
  std::vector<Pose> poses = {{1.0, 5.0, 2.5}};  // facing away from the uncovered side
  Supervisor s(params(2.0), 1, 1);
  int k = 0;
  run_until(s, rig, poses, {false}, k, 5.0, [&] { return s.activations() > 0; });
  ASSERT_EQ(s.mode(0), AgentMode::to_waypoint);
  const Eigen::Vector2d w = *s.waypoint(0);
  // Drive the leg with the exact integrator.
  double dist_prev = (w - poses[0].position()).norm();
  bool arrived = false;
  for (int n = 0; n < 3000 && !arrived; ++n, ++k) {
    poses[0] = integrate_unicycle(poses[0], s.leg_command(0, poses[0]), kDt);
    s.update(k * kDt, rig.map, poses, rig.obstacles, {false});
    arrived = s.mode(0) == AgentMode::turning;
  }
  ASSERT_TRUE(arrived);
  EXPECT_LT((w - poses[0].position()).norm(), 0.25);
  EXPECT_LT((w - poses[0].position()).norm(), dist_prev);
  EXPECT_EQ(s.events().back().kind, SupervisorEvent::Kind::arrived);
  EXPECT_EQ(s.events().back().agent, 0);
  // Turning: u = 0 at the turn rate; it keeps turning while the footprint sees nothing new.
  const Command turn = s.leg_command(0, poses[0]);
  EXPECT_EQ(turn.u, 0.0);
  EXPECT_EQ(turn.omega, 1.0);
  for (int n = 0; n < 50; ++n, ++k) s.update(k * kDt, rig.map, poses, rig.obstacles, {false});
  EXPECT_EQ(s.mode(0), AgentMode::turning);
  // The footprint touches uncovered area: back to coverage.
  s.update(k * kDt, rig.map, poses, rig.obstacles, {true});
  ++k;
  EXPECT_EQ(s.mode(0), AgentMode::coverage);
  EXPECT_FALSE(s.waypoint(0).has_value());
  EXPECT_EQ(s.events().back().kind, SupervisorEvent::Kind::resumed);
  EXPECT_EQ(s.leg_command(0, poses[0]).u, 0.0);
  EXPECT_EQ(s.leg_command(0, poses[0]).omega, 0.0);
}

TEST(SupervisorLeg, TurningStopsAfterAFullTurn) {
  const Rig rig;
  Supervisor s(params(2.0), 1, 1);
  std::vector<Pose> poses = {{1.0, 5.0, 0.0}};
  int k = 0;
  run_until(s, rig, poses, {false}, k, 5.0, [&] { return s.activations() > 0; });
  poses[0] = Pose{s.waypoint(0)->x(), s.waypoint(0)->y(), 0.0};
  const double t_arr =
      run_until(s, rig, poses, {false}, k, 10.0, [&] { return s.mode(0) == AgentMode::turning; });
  ASSERT_EQ(s.mode(0), AgentMode::turning);
  const double t_res =
      run_until(s, rig, poses, {false}, k, 20.0, [&] { return s.mode(0) == AgentMode::coverage; });
  ASSERT_EQ(s.mode(0), AgentMode::coverage);
  EXPECT_NEAR(t_res - t_arr, 2.0 * kPi, 2.0 * kDt);  // turn_rate 1 rad/s
  EXPECT_EQ(s.events().back().kind, SupervisorEvent::Kind::resumed);
}

TEST(SupervisorLeg, GivesUpWithoutProgressAndAvoidsThatWaypointNextTime) {
  const Rig rig;
  const SupervisorParams p = params(2.0);
  Supervisor s(p, 1, 1);
  const std::vector<Pose> poses = {{1.0, 5.0, 0.0}};  // never moves
  int k = 0;
  const double t_act =
      run_until(s, rig, poses, {false}, k, 5.0, [&] { return s.activations() > 0; });
  const Eigen::Vector2d first = *s.waypoint(0);
  const double t_gave = run_until(s, rig, poses, {false}, k, 30.0,
                                  [&] { return s.mode(0) != AgentMode::to_waypoint; });
  EXPECT_EQ(s.mode(0), AgentMode::coverage);
  EXPECT_GT(t_gave - t_act, p.give_up_time);
  EXPECT_LE(t_gave - t_act, p.give_up_time + 2.0 * kDt);
  ASSERT_FALSE(s.events().empty());
  EXPECT_EQ(s.events().back().kind, SupervisorEvent::Kind::gave_up);
  EXPECT_NEAR((s.events().back().waypoint - first).norm(), 0.0, 1e-12);
  // The stall test starts afresh: the next activation is a window later, elsewhere.
  const double t_next =
      run_until(s, rig, poses, {false}, k, 40.0, [&] { return s.activations() > 1; });
  ASSERT_EQ(s.activations(), 2);
  EXPECT_NEAR(t_next - t_gave, p.window, 2.0 * kDt);
  ASSERT_TRUE(s.waypoint(0).has_value());
  EXPECT_GE((*s.waypoint(0) - first).norm(), p.give_up_progress);
}

TEST(SupervisorLeg, GiveUpsDoNotLoopWithoutProgress) {
  // One robot that never moves, one uncovered square metre: every trip is given up; once all
  // were, they are forgotten and tried again, once, and then no more while E does not fall.
  Rig rig(std::vector<std::pair<int, int>>{});
  rig.cover_rect(0, 100, 0, 50);
  rig.cover_rect(0, 100, 60, 100);
  rig.cover_rect(0, 70, 50, 60);
  rig.cover_rect(80, 100, 50, 60);
  SupervisorParams p = params(2.0);
  p.standoff = 1.0;
  Supervisor s(p, 1, 1);
  const std::vector<Pose> poses = {{1.0, 2.0, 0.0}};
  auto give_ups = [&] {
    int n = 0;
    for (const SupervisorEvent& e : s.events()) n += e.kind == SupervisorEvent::Kind::gave_up;
    return n;
  };
  int k = 0;
  run_until(s, rig, poses, {false}, k, 3000.0, [] { return false; });
  const int first = give_ups();
  EXPECT_GE(first, 2);
  run_until(s, rig, poses, {false}, k, 6000.0, [] { return false; });
  EXPECT_EQ(give_ups(), first);
  EXPECT_EQ(s.mode(0), AgentMode::coverage);
}

TEST(SupervisorLeg, ProgressResetsTheGiveUpClock) {
  const Rig rig;
  const SupervisorParams p = params(2.0);
  Supervisor s(p, 1, 1);
  std::vector<Pose> poses = {{1.0, 1.0, 0.0}};
  int k = 0;
  const double t_act =
      run_until(s, rig, poses, {false}, k, 5.0, [&] { return s.activations() > 0; });
  const Eigen::Vector2d w = *s.waypoint(0);
  const double d0 = (w - poses[0].position()).norm();
  ASSERT_GT(d0, 2.5);
  // Creep 1.2 m towards the waypoint over 14 s, then stand still.
  const Eigen::Vector2d start = poses[0].position();
  const Eigen::Vector2d unit = (w - start) / d0;
  for (; k * kDt <= t_act + 14.0; ++k) {
    const double f = (k * kDt - t_act) / 14.0;
    poses[0] = Pose{start.x() + 1.2 * f * unit.x(), start.y() + 1.2 * f * unit.y(), 0.0};
    s.update(k * kDt, rig.map, poses, rig.obstacles, {false});
  }
  ASSERT_EQ(s.mode(0), AgentMode::to_waypoint);  // past 15 s would have given up without progress
  const double t_gave = run_until(s, rig, poses, {false}, k, t_act + 40.0,
                                  [&] { return s.mode(0) != AgentMode::to_waypoint; });
  // The 1 m of progress was made at about t_act + 14 * (1.0 / 1.2).
  EXPECT_NEAR(t_gave, t_act + 14.0 / 1.2 + p.give_up_time, 0.1);
  EXPECT_EQ(s.events().back().kind, SupervisorEvent::Kind::gave_up);
}

// One agent: activation, arrival (teleported onto the waypoint), resumed; E is unchanged, so
// the next stall sends it to the same closest point, which is no news: the random interior
// fallback picks instead.
Eigen::Vector2d second_waypoint(const Rig& rig, std::uint64_t seed, bool* random_pick) {
  // The first waypoint must be a plain closest-point pick.
  EXPECT_TRUE(rig.uncovered(Eigen::Vector2d(1.05, 5.05)));
  Supervisor s(params(2.0), 1, seed);
  std::vector<Pose> poses = {{1.0, 5.0, 0.0}};
  int k = 0;
  run_until(s, rig, poses, {false}, k, 5.0, [&] { return s.activations() > 0; });
  poses[0] = Pose{s.waypoint(0)->x(), s.waypoint(0)->y(), 0.0};
  run_until(s, rig, poses, {false}, k, 10.0, [&] { return s.mode(0) == AgentMode::turning; });
  run_until(s, rig, poses, {true}, k, 10.0, [&] { return s.mode(0) == AgentMode::coverage; });
  run_until(s, rig, poses, {false}, k, 20.0, [&] { return s.activations() > 1; });
  EXPECT_EQ(s.activations(), 2);
  EXPECT_TRUE(s.waypoint(0).has_value());
  *random_pick = s.events().back().random_pick;
  return s.waypoint(0).value_or(Eigen::Vector2d::Zero());
}

TEST(SupervisorRandom, FallbackIsDeterministicForASeedAndInTheInterior) {
  // Uncovered: five stripes 0.3 m wide (no interior cells) and a 2 m wide band (columns
  // 70..89, interior columns 75..84). Most uncovered cells are in stripes, so a pick that
  // ignored the interior rule would land in one.
  const Rig rig({{0, 10}, {13, 20}, {23, 30}, {33, 40}, {43, 50}, {53, 70}, {90, 100}});
  const SupervisorParams p = params(2.0);
  bool ra = false, rb = false;
  const Eigen::Vector2d a = second_waypoint(rig, 99, &ra);
  const Eigen::Vector2d b = second_waypoint(rig, 99, &rb);
  EXPECT_TRUE(ra);
  EXPECT_TRUE(rb);
  EXPECT_EQ(a, b);
  // Different seeds pick different points (the pool has thousands of cells).
  std::set<std::pair<double, double>> picks;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    bool r = false;
    const Eigen::Vector2d w = second_waypoint(rig, seed, &r);
    EXPECT_TRUE(r);
    picks.insert({w.x(), w.y()});
    // Uncovered, feasible, and interior: the cells 0.5 m away in the 8 principal directions
    // are uncovered too (or off the grid).
    EXPECT_TRUE(rig.uncovered(w));
    for (const Obstacle& o : rig.obstacles)
      EXPECT_GE((w - o.centre).norm() - o.radius, p.obstacle_clearance);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector2d q = w + 0.5 * Eigen::Vector2d(dx, dy);
        if (rig.g.xmin < q.x() && q.x() < rig.g.xmin + rig.g.nx * rig.g.h && rig.g.ymin < q.y() &&
            q.y() < rig.g.ymin + rig.g.ny * rig.g.h) {
          EXPECT_TRUE(rig.uncovered(q)) << w.transpose() << " + " << dx << "," << dy;
        }
      }
    }
  }
  EXPECT_GE(picks.size(), 2u);
}

// ---- the project's additions to the paper's supervisor ----

TEST(ViaPoint, AimsRoundAnObstacleInTheWayAndStraightOtherwise) {
  const std::vector<Obstacle> obs = {{Eigen::Vector2d(5.0, 0.3), 1.0, 1.0}};
  // Straight through the obstacle: aim beside it, on the side the segment passes (below:
  // the centre is above the line), clear of it by the clearance.
  const Eigen::Vector2d via = via_point({0, 0}, {10, 0}, obs, 2.0);
  EXPECT_LT(via.y(), 0.0);
  EXPECT_GE((via - obs[0].centre).norm(), 1.0 + 2.0 - 1e-9);
  EXPECT_GT(via.x(), 5.0);  // a little past the tangent point: it keeps rounding
  // Clear of it, or behind the agent, or beside it: straight to the goal.
  EXPECT_EQ(via_point({0, 5}, {10, 5}, obs, 2.0), Eigen::Vector2d(10, 5));
  EXPECT_EQ(via_point({7, 0}, {12, 0}, obs, 2.0), Eigen::Vector2d(12, 0));
  EXPECT_EQ(via_point({0, 0}, {4, 0}, obs, 2.0), Eigen::Vector2d(4, 0));  // goal near it
  // Following the via point from the start rounds the obstacle, well clear of its surface,
  // and arrives (keeping the safety distance is the barrier's and the surface rule's job;
  // the detour keeps a leg from running into an obstacle and stopping there).
  Pose q{0.0, 0.0, 0.0};
  double closest = 1e9;
  for (int k = 0; k < 4000 && (q.position() - Eigen::Vector2d(10, 0)).norm() > 0.2; ++k) {
    const Eigen::Vector2d aim = via_point(q.position(), {10, 0}, obs, 2.0);
    q = integrate_unicycle(q, go_to(q, aim, 1.0, 2.0), kDt);
    closest = std::min(closest, (q.position() - obs[0].centre).norm() - 1.0);
  }
  EXPECT_LT((q.position() - Eigen::Vector2d(10, 0)).norm(), 0.25);
  EXPECT_GT(closest, 0.5);
}

TEST(SupervisorStandoff, WaypointStopsShortOfTheUncoveredPointAndTheTurnFacesIt) {
  const Rig rig;  // x < 4 covered; the agent at x = 1 in the covered part
  const std::vector<Pose> poses = {{1.0, 5.0, kPi}};  // facing away from the hole
  SupervisorParams p = params(2.0);
  p.standoff = 2.0;
  p.edge_clearance = 0.5;
  Supervisor s(p, 1, 1);
  int k = 0;
  run_until(s, rig, poses, {false}, k, 5.0, [&] { return s.activations() > 0; });
  ASSERT_TRUE(s.waypoint(0).has_value());
  const Eigen::Vector2d w = *s.waypoint(0);
  // The nearest uncovered point is 2 m from the waypoint, which is inside D by the edge
  // clearance and on covered ground.
  double nearest = 1e9;
  for (int iy = 0; iy < rig.g.ny; ++iy) {
    for (int ix = 0; ix < rig.g.nx; ++ix) {
      const Eigen::Vector2d c(rig.g.centre_x(ix), rig.g.centre_y(iy));
      if (rig.uncovered(c)) nearest = std::min(nearest, (c - w).norm());
    }
  }
  EXPECT_GT(nearest, 1.8) << w.transpose();
  EXPECT_LT(nearest, 2.0 + 1e-9) << w.transpose();
  EXPECT_GE(w.x(), 0.5);
  EXPECT_FALSE(rig.uncovered(w));
  // Arrived, it turns towards the point (the short way: from heading pi, to the left or
  // right as the bearing says) rather than always left.
  std::vector<Pose> at = {{w.x(), w.y(), kPi}};
  run_until(s, rig, at, {false}, k, 10.0, [&] { return s.mode(0) == AgentMode::turning; });
  ASSERT_EQ(s.mode(0), AgentMode::turning);
  const Command c = s.leg_command(0, at[0]);
  EXPECT_EQ(c.u, 0.0);
  EXPECT_NE(c.omega, 0.0);
}

TEST(SupervisorStandoff, UnderOcclusionTheWaypointSeesItsPointPastTheObstacle) {
  // All covered but a patch on the far side of the obstacle (centre (4.5, 5), radius 0.5)
  // from the agent: the stand-off point on the agent's side looks at it through the obstacle.
  Rig rig(std::vector<std::pair<int, int>>{});
  rig.cover_rect(0, 50, 0, rig.g.ny);
  rig.cover_rect(55, rig.g.nx, 0, rig.g.ny);
  rig.cover_rect(50, 55, 0, 47);
  rig.cover_rect(50, 55, 53, rig.g.ny);
  const std::vector<Pose> poses = {{1.0, 5.0, 0.0}};
  const Disc body{rig.obstacles[0].centre, rig.obstacles[0].radius};
  for (const bool sight : {false, true}) {
    SupervisorParams p = params(2.0);
    p.standoff = 2.0;
    p.edge_clearance = 0.5;
    p.obstacle_clearance = 0.3;
    p.line_of_sight = sight;
    Supervisor s(p, 1, 1);
    int k = 0;
    run_until(s, rig, poses, {false}, k, 5.0, [&] { return s.activations() > 0; });
    ASSERT_TRUE(s.waypoint(0) && s.target(0)) << sight;
    EXPECT_GT(s.target(0)->x(), 5.0);
    EXPECT_EQ(blocks(body, *s.waypoint(0), *s.target(0)), !sight) << s.waypoint(0)->transpose();
  }
}

TEST(SupervisorIdle, ARobotWhoseFootprintMeetsNothingIsSentAlone) {
  const Rig rig;
  // Two agents: one keeps touching uncovered cells (E keeps... the test feeds it), one idle.
  const std::vector<Pose> poses = {{1.0, 5.0, 0.0}, {1.0, 2.0, 0.0}};
  SupervisorParams p = params(2.0);
  p.send_idle_robots = true;
  Supervisor s(p, 2, 1);
  for (int k = 0; k < 300; ++k) s.update(k * kDt, rig.map, poses, rig.obstacles, {true, false});
  EXPECT_EQ(s.mode(0), AgentMode::coverage);
  EXPECT_EQ(s.mode(1), AgentMode::to_waypoint);
  EXPECT_EQ(s.activations(), 0);  // not a team activation
  EXPECT_EQ(s.sends_alone(), 1);
}

}  // namespace
}  // namespace covsim
