// The isotropic baseline: the disk footprint (its area, its integral of S, its gradient, the
// footprint pass on it) and the controller that follows its gradient.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "covsim/core/coverage_law.hpp"
#include "covsim/core/isotropic_controller.hpp"
#include "covsim/core/team.hpp"
#include "covsim/core/unicycle.hpp"

namespace covsim {
namespace {

SensingParams disk_of(double R, double alpha) {
  SensingParams sp{R, alpha};
  sp.shape = FootprintShape::disk;
  return sp;
}

const SensingParams kCone{6.0, kPi / 6.0};
const SensingParams kDisk = disk_of(6.0, kPi / 6.0);
const CoverageParams kCoverage{0.7, 0.3, 1.0};

std::shared_ptr<const std::vector<std::uint8_t>> mask_for(const Grid& g,
                                                          const std::vector<Obstacle>& o) {
  return std::make_shared<const std::vector<std::uint8_t>>(domain_mask(g, o));
}

// The midpoint sum of S over a fine grid around an agent at the origin, m^2.
double grid_integral(const SensingParams& sp, double h) {
  const Pose q{0.0, 0.0, 0.3};
  double sum = 0.0;
  const int n = static_cast<int>(std::ceil(sp.R / h));
  for (int iy = -n; iy < n; ++iy)
    for (int ix = -n; ix < n; ++ix) sum += sensing(sp, q, {(ix + 0.5) * h, (iy + 0.5) * h});
  return sum * h * h;
}

TEST(DiskSensing, HasTheConesArea) {
  for (const auto& [R, alpha] : {std::pair{6.0, kPi / 6.0}, {3.0, 0.2}, {10.0, 1.4}}) {
    const double r0 = disk_radius(disk_of(R, alpha));
    EXPECT_NEAR(kPi * r0 * r0, alpha * R * R, 1e-12 * alpha * R * R) << R << " " << alpha;
  }
  EXPECT_NEAR(disk_radius(kDisk), 2.449489742783178, 1e-12);
}

TEST(DiskSensing, IntegralOfSEqualsTheCones) {
  // The closed form against a brute-force sum of the cone's own S; then the disk against both.
  const double cone = grid_integral(kCone, 0.005);
  EXPECT_NEAR(cone_sensing_integral(kCone), cone, 2e-3 * cone);
  EXPECT_NEAR(cone_sensing_integral(kCone), 3.192059, 1e-6);
  const double disk = grid_integral(kDisk, 0.005);
  EXPECT_NEAR(disk, cone, 5e-3 * cone);
  EXPECT_NEAR(disk_peak(kDisk) * kPi * std::pow(disk_radius(kDisk), 2) / 3.0,
              cone_sensing_integral(kCone), 1e-12);
  for (const auto& [R, alpha] : {std::pair{3.0, 0.2}, {10.0, 1.4}}) {
    const double c = grid_integral(SensingParams{R, alpha}, 0.01);
    EXPECT_NEAR(grid_integral(disk_of(R, alpha), 0.01), c, 5e-3 * c) << R << " " << alpha;
  }
}

TEST(DiskSensing, IsTheBumpAroundTheRobot) {
  const Pose q{1.0, -2.0, 2.5};
  const double r0 = disk_radius(kDisk), M = disk_peak(kDisk);
  EXPECT_DOUBLE_EQ(sensing(kDisk, q, {1.0, -2.0}), M);
  EXPECT_DOUBLE_EQ(sensing_supremum(kDisk), M);
  // Behind the heading as ahead of it: the disk knows no heading.
  for (double a : {0.0, 1.0, 2.5, 4.0}) {
    const Eigen::Vector2d p(1.0 + 0.5 * r0 * std::cos(a), -2.0 + 0.5 * r0 * std::sin(a));
    EXPECT_NEAR(sensing(kDisk, q, p), M * 0.5625, 1e-12) << a;
    EXPECT_TRUE(in_sector(kDisk, q, p));
  }
  EXPECT_FALSE(in_sector(kDisk, q, {1.0 + 1.001 * r0, -2.0}));
  EXPECT_EQ(sensing(kDisk, q, {1.0, -2.0 - 1.001 * r0}), 0.0);
  const Bounds b = sector_bounds(kDisk, q);
  EXPECT_DOUBLE_EQ(b.xmin, 1.0 - r0);
  EXPECT_DOUBLE_EQ(b.xmax, 1.0 + r0);
  EXPECT_DOUBLE_EQ(b.ymin, -2.0 - r0);
  EXPECT_DOUBLE_EQ(b.ymax, -2.0 + r0);
  double x0 = 0.0, x1 = 0.0;
  ASSERT_TRUE(sector_row_span(kDisk, q, -2.0 + 0.6 * r0, x0, x1));
  EXPECT_NEAR(x0, 1.0 - 0.8 * r0, 1e-12);
  EXPECT_NEAR(x1, 1.0 + 0.8 * r0, 1e-12);
  EXPECT_FALSE(sector_row_span(kDisk, q, -2.0 + 1.01 * r0, x0, x1));
}

TEST(DiskSensing, GradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r0 = disk_radius(kDisk);
  const double eps = 1e-6;
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const Pose q{u(rng), u(rng), kPi * u(rng)};
    const Eigen::Vector2d p(q.x + r0 * u(rng), q.y + r0 * u(rng));
    const SensingValue v = sensing_with_gradient(kDisk, q, p);
    EXPECT_DOUBLE_EQ(v.S, sensing(kDisk, q, p));
    if (v.S == 0.0) {
      EXPECT_EQ(v.dS_dq, Eigen::Vector3d::Zero());
      continue;
    }
    auto at = [&](double dx, double dy, double dth) {
      return sensing(kDisk, {q.x + dx, q.y + dy, q.theta + dth}, p);
    };
    const double fx = (at(eps, 0, 0) - at(-eps, 0, 0)) / (2 * eps);
    const double fy = (at(0, eps, 0) - at(0, -eps, 0)) / (2 * eps);
    const double ft = (at(0, 0, eps) - at(0, 0, -eps)) / (2 * eps);
    EXPECT_NEAR(v.dS_dq.x(), fx, 1e-6) << k;
    EXPECT_NEAR(v.dS_dq.y(), fy, 1e-6) << k;
    EXPECT_EQ(v.dS_dq.z(), 0.0);
    EXPECT_EQ(ft, 0.0);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

// Law integrals of the disk by brute force over every cell of the grid, in double precision.
FootprintSums reference_sums(const CoverageMap& m, const Pose& q) {
  FootprintSums s;
  const Grid& g = m.grid();
  const double c = std::cos(q.theta), sn = std::sin(q.theta);
  for (int iy = 0; iy < g.ny; ++iy) {
    for (int ix = 0; ix < g.nx; ++ix) {
      if (!m.mask()[g.index(ix, iy)]) continue;
      const SensingValue v = sensing_with_gradient(kDisk, q, {g.centre_x(ix), g.centre_y(iy)});
      if (v.S <= 0.0) continue;
      const double w = std::max(0.0, m.c_star() - static_cast<double>(m.at(ix, iy)));
      if (w == 0.0) continue;  // covered: the pass skips it
      const double hp = 3.0 * w * w;
      s.a1 += hp * (v.dS_dq[0] * c + v.dS_dq[1] * sn);
      s.a2 += hp * (-v.dS_dq[0] * sn + v.dS_dq[1] * c);
      s.hS += hp * v.S;
      ++s.cells_inside;
    }
  }
  s.a1 *= g.cell_area();
  s.a2 *= g.cell_area();
  s.hS *= g.cell_area();
  return s;
}

TEST(DiskFootprintPass, MatchesABruteForceSum) {
  const Grid g = make_grid(Domain{0, 0, 8, 6}, 0.05);
  const std::vector<Obstacle> obstacles{Obstacle{{5.0, 3.0}, 0.6, 1.0}};
  for (const CoverageMap::Layout layout :
       {CoverageMap::Layout::dense, CoverageMap::Layout::tiled}) {
    // A coverage history, so that h' varies over the footprint.
    CoverageMap textured(g, mask_for(g, obstacles), kCoverage.c_star, CoverageMap::Tracking::errors,
                         layout);
    FootprintPatch patch;
    for (int k = 0; k < 12; ++k)
      footprint_pass(kDisk, kCoverage, {1.0 + 0.5 * k, 1.5 + 0.2 * k, 0.0}, 0.4, textured, nullptr,
                     patch);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> ux(-1.0, 9.0), uy(-1.0, 7.0), ut(-kPi, kPi);
    for (int k = 0; k < 20; ++k) {
      const Pose q{ux(rng), uy(rng), ut(rng)};
      CoverageMap m = textured;
      const FootprintSums ref = reference_sums(m, q);
      const FootprintSums fast = footprint_pass(kDisk, kCoverage, q, 0.01, m, nullptr, patch);
      const double scale = std::abs(ref.a1) + std::abs(ref.a2) + 1e-12;
      EXPECT_NEAR(fast.a1, ref.a1, 1e-5 * scale) << q.x << "," << q.y << "," << q.theta;
      EXPECT_NEAR(fast.a2, ref.a2, 1e-5 * scale) << q.x << "," << q.y << "," << q.theta;
      EXPECT_NEAR(fast.hS, ref.hS, 1e-5 * std::abs(ref.hS) + 1e-12);
      EXPECT_EQ(fast.cells_inside, ref.cells_inside);
      EXPECT_GE(fast.cells_visited, fast.cells_evaluated);
      EXPECT_GE(fast.cells_evaluated, fast.cells_inside);
      // The incremental sums of the own map stay those of its values.
      const double e = m.error();
      const std::int64_t uncovered = m.uncovered_cells();
      m.recompute_sums();
      EXPECT_NEAR(e, m.error(), 1e-9 * (m.error() + 1.0));
      EXPECT_EQ(uncovered, m.uncovered_cells());
    }
  }
}

TEST(DiskFootprintPass, DepositsTheIntegralOfS) {
  const Grid g = make_grid(Domain{0, 0, 10, 10}, 0.05);
  CoverageMap m(g, mask_for(g, {}), kCoverage.c_star);
  FootprintPatch patch;
  const double dt = 0.1;
  const Pose q{5.02, 4.97, 1.0};
  const FootprintSums s = footprint_pass(kDisk, kCoverage, q, dt, m, nullptr, patch);
  double deposited = 0.0;
  for (float v : m.values()) deposited += v;
  const double expected = cone_sensing_integral(kCone) * dt;
  EXPECT_NEAR(deposited * g.cell_area(), expected, 5e-3 * expected);
  // On a fresh map h' = 3 C*^2 everywhere: hS is that times the integral.
  EXPECT_NEAR(s.hS, 3.0 * 0.49 * cone_sensing_integral(kCone), 5e-3 * s.hS);
  // The disk's symmetry: on a uniform map the gradient integrates to nothing.
  EXPECT_NEAR(s.a1, 0.0, 1e-3 * s.hS);
  EXPECT_NEAR(s.a2, 0.0, 1e-3 * s.hS);
  // Its cells are those of a disk of the cone's area.
  EXPECT_NEAR(static_cast<double>(s.cells_inside) * g.cell_area(), kPi / 6.0 * 36.0, 0.01 * 18.85);
}

// A map whose cells satisfying `covered` hold Q = C*, the rest Q = 0.
CoverageMap covered_where(const Grid& g, const std::function<bool(double, double)>& covered) {
  CoverageMap m(g, mask_for(g, {}), kCoverage.c_star, CoverageMap::Tracking::errors,
                CoverageMap::Layout::tiled);
  FootprintPatch p;
  for (int iy = 0; iy < g.ny; ++iy) {
    p.iy.push_back(iy);
    p.ix0.push_back(0);
    p.count.push_back(g.nx);
    p.offset.push_back(static_cast<int>(p.dq.size()));
    for (int ix = 0; ix < g.nx; ++ix)
      p.dq.push_back(covered(g.centre_x(ix), g.centre_y(iy)) ? 1.0f : 0.0f);
  }
  m.deposit(p);
  return m;
}

struct CommandCase {
  Command cmd;
  FootprintSums sums;
};

// The controller's command for one robot at q on `map`, with nobody near and nothing behind.
CommandCase command_on(const CoverageMap& map, const Pose& q) {
  PaperControllerParams p;
  p.coverage = kCoverage;
  p.sensing = kDisk;
  p.domain = Domain{0, 0, 20, 20};
  IsotropicController c(p, 1);
  CoverageMap m = map;
  FootprintPatch patch;
  CommandCase out;
  out.sums = footprint_pass(kDisk, kCoverage, q, 0.01, m, &map, patch);
  const std::vector<Neighbour> neighbours;
  const std::vector<RearReading> rear;
  RobotView v;
  v.pose = q;
  v.dt = 0.01;
  v.own_map = &map;
  v.sums = &out.sums;
  v.footprint = &patch;
  v.neighbours = &neighbours;
  v.rear = &rear;
  out.cmd = c.command(v).cmd;
  return out;
}

TEST(IsotropicController, TurnsItsAxisTowardsTheGradient) {
  const Grid g = make_grid(Domain{0, 0, 20, 20}, 0.05);
  const Pose q{10.0, 10.0, 0.0};
  // Uncovered area only ahead and to the left: it turns left and drives on.
  const CommandCase front_left =
      command_on(covered_where(g, [](double x, double y) { return !(x > 10.0 && y > 10.0); }), q);
  EXPECT_GT(front_left.sums.a2, 0.0);
  EXPECT_NEAR(front_left.sums.a1, front_left.sums.a2, 1e-3 * front_left.sums.a2);
  EXPECT_NEAR(front_left.cmd.omega, kCoverage.k_omega * kPi / 4.0, 1e-3);
  EXPECT_NEAR(front_left.cmd.u, kCoverage.k_u * front_left.sums.a1, 1e-12);
  EXPECT_GT(front_left.cmd.u, 0.0);
  // Only to its left, a little ahead: it turns left.
  const CommandCase left =
      command_on(covered_where(g, [](double x, double y) { return !(x > 9.5 && y > 10.0); }), q);
  EXPECT_GT(left.cmd.omega, 0.0);
  EXPECT_GT(left.cmd.u, 0.0);
  // Behind and to the left: the axis's nearer end is behind, so it turns right and backs.
  const CommandCase back_left =
      command_on(covered_where(g, [](double x, double y) { return !(x < 10.0 && y > 10.0); }), q);
  EXPECT_LT(back_left.cmd.omega, 0.0);
  EXPECT_LT(back_left.cmd.u, 0.0);
  EXPECT_NEAR(back_left.cmd.omega, -kCoverage.k_omega * kPi / 4.0, 1e-3);
  // Everything covered: no gradient, no command.
  const CommandCase covered = command_on(covered_where(g, [](double, double) { return true; }), q);
  EXPECT_EQ(covered.sums.a1, 0.0);
  EXPECT_EQ(covered.sums.a2, 0.0);
  EXPECT_EQ(covered.cmd.u, 0.0);
  EXPECT_EQ(covered.cmd.omega, 0.0);
}

TEST(IsotropicController, FoldsTheGradientsAngleOntoItsAxis) {
  EXPECT_DOUBLE_EQ(wrap_to_half_pi(0.3), 0.3);
  EXPECT_DOUBLE_EQ(wrap_to_half_pi(kPi - 0.3), -0.3);
  EXPECT_DOUBLE_EQ(wrap_to_half_pi(-kPi + 0.3), 0.3);
  EXPECT_DOUBLE_EQ(wrap_to_half_pi(kPi / 2), kPi / 2);
  EXPECT_NEAR(wrap_to_half_pi(-kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_to_half_pi(2.0 * kPi + 0.2), 0.2, 1e-12);
}

TEST(IsotropicController, RoundingNoiseIsNoGradient) {
  // A robot at rest on its own symmetric coverage: its gradient is rounding noise, whose atan2
  // would turn it by up to k_omega pi / 2.
  const double r0 = disk_radius(kDisk);
  FootprintSums s;
  EXPECT_EQ(isotropic_command(kCoverage, s, r0).u, 0.0);
  EXPECT_EQ(isotropic_command(kCoverage, s, r0).omega, 0.0);
  s.hS = 4.0;
  s.a1 = -5.6e-17;
  s.a2 = 5.7e-16;
  EXPECT_EQ(isotropic_command(kCoverage, s, r0).u, 0.0);
  EXPECT_EQ(isotropic_command(kCoverage, s, r0).omega, 0.0);
  s.a1 = -1e-4;
  s.a2 = 1e-4;
  EXPECT_LT(isotropic_command(kCoverage, s, r0).u, 0.0);
  EXPECT_NEAR(isotropic_command(kCoverage, s, r0).omega, -kPi / 4.0, 1e-12);
}

TEST(IsotropicController, NamesItselfAndWantsTheDisk) {
  PaperControllerParams p;
  p.sensing = kDisk;
  EXPECT_EQ(IsotropicController(p, 2).name(), "isotropic");
  p.sensing = kCone;
  EXPECT_THROW(IsotropicController(p, 2), std::invalid_argument);
}

TEST(IsotropicController, LeavesAZeroGradientForTheNearestUncoveredCell) {
  // A robot at rest on a uniform map: its disk is symmetric, its gradient zero, and H&S's law
  // alone would keep it there; the escape sends it on from the first step.
  const Domain d{0, 0, 20, 20};
  const Grid g = make_grid(d, 0.05);
  CoverageTeam team(g, {}, 1, kDisk, kCoverage, LawMap::own);
  PaperControllerParams p;
  p.coverage = kCoverage;
  p.sensing = kDisk;
  p.domain = d;
  IsotropicController c(p, 1);
  std::vector<Pose> poses{{10.0, 10.0, 0.0}};
  const std::vector<Obstacle> obstacles;
  const std::vector<Neighbour> neighbours;
  const std::vector<RearReading> rear;
  const double dt = 0.01, r0 = disk_radius(kDisk);
  bool moved_early = false;
  for (int step = 0; step < 300; ++step) {
    team.step(poses, dt, 1);
    std::vector<bool> touches{team.uncovered_in_footprint(0) > 0};
    TeamView tv;
    tv.t = step * dt;
    tv.dt = dt;
    tv.poses = &poses;
    tv.global = &team.global_map();
    tv.obstacles = &obstacles;
    tv.touches = &touches;
    tv.progressing = &touches;
    c.begin_step(tv);
    RobotView v;
    v.t = tv.t;
    v.dt = dt;
    v.pose = poses[0];
    v.own_map = &team.own_map(0);
    v.sums = &team.sums(0);
    v.footprint = &team.patch(0);
    v.neighbours = &neighbours;
    v.rear = &rear;
    if (step == 0) {
      EXPECT_EQ(isotropic_command(kCoverage, team.sums(0), r0).u, 0.0);
    }
    const ControlOutput out = c.command(v);
    if (step < 5 && out.cmd.u != 0.0) {
      moved_early = true;
      // Towards an uncovered cell just outside its disk, which the heatmaps show.
      ASSERT_TRUE(c.escape_target(0).has_value());
      const Eigen::Vector2d to = *c.escape_target(0) - poses[0].position();
      if (step == 0) {
        EXPECT_GE(to.norm(), r0);
        EXPECT_LT(to.norm(), r0 + g.h);
      }
      EXPECT_GT(out.cmd.u * (std::cos(poses[0].theta) * to.x() + std::sin(poses[0].theta) * to.y()),
                0.0);
      EXPECT_EQ(out.waypoint, c.escape_target(0));
    }
    poses[0] = integrate_unicycle(poses[0], out.cmd, dt);
  }
  EXPECT_TRUE(moved_early);
  // Three seconds on it has left its start by more than a third of its disk, and covers.
  EXPECT_GT((poses[0].position() - Eigen::Vector2d(10.0, 10.0)).norm(), 0.8);
}

TEST(IsotropicController, ARobotHeldInPlaceEscapesAfterTheWindow) {
  // Its gradient pulls it on (uncovered area ahead) but it does not move, as at an obstacle's
  // barrier: for the supervisor's window it keeps to the law, then it escapes.
  const Grid g = make_grid(Domain{0, 0, 20, 20}, 0.05);
  const CoverageMap map = covered_where(g, [](double x, double) { return x < 10.5; });
  PaperControllerParams p;
  p.coverage = kCoverage;
  p.sensing = kDisk;
  p.domain = Domain{0, 0, 20, 20};
  p.supervisor.enabled = false;  // E stands still too: its stall test would send the robot on
  IsotropicController c(p, 1);
  const Pose q{10.0, 10.0, 0.0};
  CoverageMap own = map;
  FootprintPatch patch;
  const FootprintSums sums = footprint_pass(kDisk, kCoverage, q, 0.1, own, &map, patch);
  const std::vector<Pose> poses{q};
  const std::vector<bool> touches{true};
  const std::vector<Obstacle> obstacles;
  const std::vector<Neighbour> neighbours;
  const std::vector<RearReading> rear;
  const Command law = isotropic_command(kCoverage, sums, disk_radius(kDisk));
  ASSERT_GT(law.u, 0.05);
  for (int step = 0; step <= 101; ++step) {
    TeamView tv;
    tv.t = step * 0.1;
    tv.dt = 0.1;
    tv.poses = &poses;
    tv.global = &map;
    tv.obstacles = &obstacles;
    tv.touches = &touches;
    tv.progressing = &touches;
    c.begin_step(tv);
    RobotView v;
    v.t = tv.t;
    v.dt = 0.1;
    v.pose = q;
    v.own_map = &map;
    v.sums = &sums;
    v.footprint = &patch;
    v.neighbours = &neighbours;
    v.rear = &rear;
    const ControlOutput out = c.command(v);
    if (tv.t < p.supervisor.window - 1e-9) {
      EXPECT_EQ(out.cmd.u, law.u) << tv.t;
      EXPECT_FALSE(c.escape_target(0).has_value()) << tv.t;
    }
  }
  ASSERT_TRUE(c.escape_target(0).has_value());
  EXPECT_GE((*c.escape_target(0) - q.position()).norm(), disk_radius(kDisk));
}

TEST(IsotropicRun, UncoveredFractionNeverIncreases) {
  const Domain d{0, 0, 20, 16};
  const Grid g = make_grid(d, 0.1);
  CoverageTeam team(g, {}, 3, kDisk, kCoverage, LawMap::own);
  PaperControllerParams p;
  p.coverage = kCoverage;
  p.sensing = kDisk;
  p.domain = d;
  p.supervisor.standoff = 0.5 * disk_radius(kDisk);
  IsotropicController c(p, 3);
  std::vector<Pose> poses{{4.0, 4.0, 0.3}, {15.0, 5.0, 2.0}, {10.0, 12.0, -1.5}};
  const std::vector<Obstacle> obstacles;
  const std::vector<Neighbour> neighbours;
  const std::vector<RearReading> rear;
  const double dt = 0.05;
  const double E0 = team.global_map().uncovered_fraction();
  double E = E0, travelled = 0.0;
  // Two minutes: a robot at rest on its own symmetric coverage has no gradient and escapes to
  // the nearest uncovered cell, then the law takes it over.
  for (int step = 0; step < 2400; ++step) {
    const double t = step * dt;
    team.step(poses, dt, 1);
    const double now = team.global_map().uncovered_fraction();
    ASSERT_LE(now, E) << "step " << step;
    E = now;
    std::vector<bool> touches(3);
    for (std::size_t i = 0; i < 3; ++i) touches[i] = team.uncovered_in_footprint(i) > 0;
    TeamView tv;
    tv.t = t;
    tv.dt = dt;
    tv.poses = &poses;
    tv.global = &team.global_map();
    tv.obstacles = &obstacles;
    tv.touches = &touches;
    tv.progressing = &touches;
    c.begin_step(tv);
    for (std::size_t i = 0; i < 3; ++i) {
      RobotView v;
      v.id = i;
      v.t = t;
      v.dt = dt;
      v.pose = poses[i];
      v.own_map = &team.own_map(i);
      v.sums = &team.sums(i);
      v.footprint = &team.patch(i);
      v.neighbours = &neighbours;
      v.rear = &rear;
      const Pose next = integrate_unicycle(poses[i], c.command(v).cmd, dt);
      travelled += (next.position() - poses[i].position()).norm();
      poses[i] = next;
    }
  }
  // The counts kept step by step are those of the maps' values.
  CoverageMap global = team.global_map();
  global.recompute_sums();
  EXPECT_EQ(global.uncovered_cells(), team.global_map().uncovered_cells());
  for (std::size_t i = 0; i < 3; ++i) {
    CoverageMap own = team.own_map(i);
    own.recompute_sums();
    EXPECT_EQ(own.uncovered_cells(), team.own_map(i).uncovered_cells()) << i;
    EXPECT_NEAR(own.error(), team.own_map(i).error(), 1e-9 * own.error()) << i;
  }
  // It covers: the robots drive and E falls well below its start.
  EXPECT_GT(travelled, 10.0);
  EXPECT_LT(E, E0 - 0.2);
}

}  // namespace
}  // namespace covsim
