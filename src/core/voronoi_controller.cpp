#include "covsim/core/voronoi_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "covsim/core/supervisor.hpp"
#include "covsim/core/unicycle.hpp"
#include "covsim/core/visibility.hpp"

namespace covsim {

std::vector<std::optional<Eigen::Vector2d>> weighted_centroids(const CoverageMap& map,
                                                               const std::vector<Pose>& poses) {
  const Grid& g = map.grid();
  const std::vector<float>& q = map.values();
  const std::vector<std::uint8_t>& mask = map.mask();
  const float c_star = static_cast<float>(map.c_star());
  const std::size_t n = poses.size();
  std::vector<double> mass(n, 0.0), mx(n, 0.0), my(n, 0.0);
  for (int iy = 0; iy < g.ny; ++iy) {
    const double y = g.centre_y(iy);
    for (int ix = 0; ix < g.nx; ++ix) {
      const std::size_t k = g.index(ix, iy);
      if (!mask[k] || !(q[k] < c_star)) continue;
      const double x = g.centre_x(ix);
      std::size_t best = 0;
      double best_d2 = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < n; ++i) {
        const double dx = x - poses[i].x, dy = y - poses[i].y;
        const double d2 = dx * dx + dy * dy;
        if (d2 < best_d2) {
          best_d2 = d2;
          best = i;
        }
      }
      const double phi = static_cast<double>(c_star - q[k]);
      mass[best] += phi;
      mx[best] += phi * x;
      my[best] += phi * y;
    }
  }
  std::vector<std::optional<Eigen::Vector2d>> out(n);
  for (std::size_t i = 0; i < n; ++i)
    if (mass[i] > 0.0) out[i] = Eigen::Vector2d(mx[i] / mass[i], my[i] / mass[i]);
  return out;
}

std::optional<Eigen::Vector2d> viewpoint(const Domain& d, const std::vector<Obstacle>& obstacles,
                                         const Eigen::Vector2d& goal, const Eigen::Vector2d& from,
                                         double distance, double margin, double clearance,
                                         bool line_of_sight) {
  auto feasible = [&](const Eigen::Vector2d& w) {
    if (w.x() < d.xmin + margin || w.x() > d.xmax - margin || w.y() < d.ymin + margin ||
        w.y() > d.ymax - margin)
      return false;
    for (const Obstacle& o : obstacles) {
      if ((w - o.centre).norm() - o.radius < clearance) return false;
      if (line_of_sight && blocks(Disc{o.centre, o.radius}, w, goal)) return false;
    }
    return true;
  };
  const Eigen::Vector2d back = from - goal;
  const double a0 = back.squaredNorm() > 0.0 ? std::atan2(back.y(), back.x()) : 0.0;
  constexpr int kDirections = 24;
  for (const double reach : {distance, 1.5 * distance}) {
    for (int k = 0; k < kDirections; ++k) {
      const int step = (k + 1) / 2 * (k % 2 == 0 ? 1 : -1);
      const double a = a0 + 2.0 * kPi * step / kDirections;
      const Eigen::Vector2d w = goal + reach * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (feasible(w)) return w;
    }
  }
  return std::nullopt;
}

VoronoiController::VoronoiController(const VoronoiParams& p, std::size_t robots)
    : p_(p),
      goals_(robots),
      fallback_(robots, false),
      search_(1),
      specks_(1),
      rear_turns_(robots) {}

void VoronoiController::begin_step(const TeamView& team) {
  if (team.t < next_at_ - 1e-9) return;
  next_at_ = team.t + p_.period;
  const CoverageMap& global = *team.global;
  const Grid& g = global.grid();
  if (!search_sized_) {
    search_ =
        UncoveredSearch(static_cast<std::size_t>(std::ceil(p_.min_region_area / g.cell_area())));
    search_sized_ = true;
  }
  const std::vector<Pose>& poses = *team.poses;
  const std::vector<std::optional<Eigen::Vector2d>> centroids = weighted_centroids(global, poses);
  search_.begin(global);
  bool specks_begun = false;
  auto nearest_robot = [&](const Eigen::Vector2d& p) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < poses.size(); ++j)
      if ((p - poses[j].position()).squaredNorm() < (p - poses[best].position()).squaredNorm())
        best = j;
    return best;
  };
  for (std::size_t i = 0; i < goals_.size(); ++i) {
    // The centroid of uncovered mass in a ring, or between two patches, lies on covered ground,
    // where a robot at rest would see nothing (Lloyd's fixed point, with the coverage still
    // missing): as Breitenmoser et al. project the centroid of a non-convex cell onto the cell,
    // the goal is the uncovered cell of its own cell nearest to the centroid.
    std::optional<std::size_t> k;
    if (centroids[i])
      k = search_.nearest(*centroids[i],
                          [&](std::size_t c) { return nearest_robot(g.centre(c)) == i; });
    // Cortes et al.'s robot with no mass in its cell stays where it is, idle for good on a map
    // being covered; so would one whose cell holds only specks below min_region_area: it goes
    // to the nearest uncovered cell of D instead, and its cell follows it.
    fallback_[i] = !k;
    if (!k) k = search_.nearest(poses[i].position(), [](std::size_t) { return true; });
    // Once nothing but specks below min_region_area is left anywhere, they are visited last,
    // as the supervisor's end phase visits them, each by the robot whose cell holds it if
    // there is one: without this the team parks with E > 0 for good.
    if (!k) {
      if (!specks_begun) {
        specks_.begin(global);
        specks_begun = true;
      }
      const Eigen::Vector2d at = poses[i].position();
      k = specks_.nearest(at, [&](std::size_t c) { return nearest_robot(g.centre(c)) == i; });
      if (!k) k = specks_.nearest(at, [](std::size_t) { return true; });
    }
    goals_[i] = k ? std::optional<Eigen::Vector2d>(g.centre(*k)) : std::nullopt;
  }
}

ControlOutput VoronoiController::command(const RobotView& v) {
  const std::size_t i = v.id;
  const Pose& q = v.pose;
  ControlOutput out;
  out.mode = fallback_[i] ? AgentMode::to_waypoint : AgentMode::coverage;
  out.waypoint = goals_[i];
  Command nominal;
  if (goals_[i]) {
    // It looks at its goal from the middle of its cone's range, where the cone is 2 (R / 2)
    // tan(alpha) wide (3.5 m for the paper's), and goes round an obstacle on its way there as
    // the supervisor's legs do; with no viewpoint it drives at the goal, its cone ahead.
    const Eigen::Vector2d& g = *goals_[i];
    const std::optional<Eigen::Vector2d> w =
        viewpoint(p_.domain, p_.obstacles, g, q.position(), 0.5 * p_.sensing.R, p_.edge_clearance,
                  p_.obstacle_clearance, p_.line_of_sight);
    const Eigen::Vector2d to = w ? *w : g;
    if (w && (*w - q.position()).norm() <= p_.arrive_tolerance) {
      const Eigen::Vector2d ahead = g - q.position();
      nominal = {0.0, p_.heading_gain * wrap_angle(std::atan2(ahead.y(), ahead.x()) - q.theta)};
    } else {
      const Eigen::Vector2d at = q.position();
      const Eigen::Vector2d aim = via_point(at, to, p_.obstacles, p_.obstacle_clearance);
      nominal = go_to(q, at + slide_round(at, aim - at, p_.obstacles, p_.obstacle_clearance),
                      p_.cruise_speed, p_.heading_gain);
    }
  }
  // In safe mode the safety layer alone guards it, as the paper's controller (unless
  // avoidance.safe_guard asks for the strategy under it).
  StrategyResult sr;
  if (p_.safe_mode && !p_.avoidance.strategy_in_safe_mode) {
    sr.cmd = nominal;
  } else {
    sr = switching_strategy(p_.avoidance, q, nominal, *v.neighbours, *v.rear, p_.turn_rate,
                            rear_turns_.committed(i));
  }
  sr = rear_turns_.settle(i, sr, nominal, p_.safe_mode, v.t, p_.avoidance.wedge_hold,
                          out.rear_refused);
  out.strategy = sr.which;
  out.cmd = sr.cmd;
  out.law = nominal;
  out.obstacle_bound = sr.obstacle_bound;
  return out;
}

}  // namespace covsim
