#include "core/voronoi_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/supervisor.hpp"
#include "core/unicycle.hpp"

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

Command look_at(const Pose& q, const Eigen::Vector2d& goal, double distance, double speed,
                double gain) {
  const Eigen::Vector2d to = goal - q.position();
  const double error = wrap_angle(std::atan2(to.y(), to.x()) - q.theta);
  const double e = to.norm() - distance;
  const double c = std::cos(error);
  const double u = e > 0.0 ? std::min(speed, e) * std::max(0.0, c) : std::max(-speed, e) * c;
  return {u, gain * error};
}

VoronoiController::VoronoiController(const VoronoiParams& p, std::size_t robots)
    : p_(p),
      goals_(robots),
      fallback_(robots, false),
      search_(1),
      rear_turns_(robots) {}

void VoronoiController::begin_step(const TeamView& team) {
  if (team.t < next_at_ - 1e-9) return;
  next_at_ = team.t + p_.period;
  const CoverageMap& global = *team.global;
  const Grid& g = global.grid();
  if (!search_sized_) {
    search_ = UncoveredSearch(
        static_cast<std::size_t>(std::ceil(p_.min_region_area / g.cell_area())));
    search_sized_ = true;
  }
  const std::vector<Pose>& poses = *team.poses;
  const std::vector<std::optional<Eigen::Vector2d>> centroids = weighted_centroids(global, poses);
  search_.begin(global);
  auto centre = [&](std::size_t k) {
    return Eigen::Vector2d(g.centre_x(static_cast<int>(k % static_cast<std::size_t>(g.nx))),
                           g.centre_y(static_cast<int>(k / static_cast<std::size_t>(g.nx))));
  };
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
    if (centroids[i]) {
      k = search_.nearest(*centroids[i],
                          [&](std::size_t c) { return nearest_robot(centre(c)) == i; });
    } else {
      // Cortes et al.'s robot with no mass in its cell stays where it is, idle for good on a
      // map being covered: it goes to the nearest uncovered cell instead, and its cell follows.
      k = search_.nearest(poses[i].position(), [](std::size_t) { return true; });
    }
    fallback_[i] = !centroids[i];
    goals_[i] = k ? std::optional<Eigen::Vector2d>(centre(*k)) : std::nullopt;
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
    // tan(alpha) wide (3.5 m for the paper's); round an obstacle on the way as the
    // supervisor's legs do.
    const double view = 0.5 * p_.sensing.R;
    const Eigen::Vector2d aim =
        via_point(q.position(), *goals_[i], p_.obstacles, p_.obstacle_clearance);
    nominal = aim == *goals_[i]
                  ? look_at(q, aim, view, p_.cruise_speed, p_.heading_gain)
                  : go_to(q, aim, p_.cruise_speed, p_.heading_gain);
  }
  StrategyResult sr = switching_strategy(p_.avoidance, q, nominal, *v.neighbours, *v.rear,
                                         p_.turn_rate, rear_turns_.committed(i));
  sr = rear_turns_.settle(i, sr, nominal, p_.safe_mode, v.t, out.rear_refused);
  out.strategy = sr.which;
  out.cmd = sr.cmd;
  out.law = nominal;
  out.obstacle_bound = sr.obstacle_bound;
  return out;
}

}  // namespace covsim
