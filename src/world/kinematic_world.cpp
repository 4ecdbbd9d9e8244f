#include "covsim/world/kinematic_world.hpp"

#include <cmath>

namespace covsim {

KinematicWorld::KinematicWorld(std::vector<Pose> poses, double body_radius,
                               std::vector<Obstacle> obstacles, std::optional<Domain> arena)
    : poses_(std::move(poses)),
      velocity_(poses_.size(), Eigen::Vector2d::Zero()),
      commands_(poses_.size()),
      body_radius_(body_radius),
      obstacles_(std::move(obstacles)),
      arena_(arena),
      robot_grid_(kGridCell),
      obstacle_grid_(kGridCell) {
  obstacle_grid_.build(obstacles_);
  index_robots();
}

void KinematicWorld::index_robots() {
  positions_.resize(poses_.size());
  for (std::size_t i = 0; i < poses_.size(); ++i) positions_[i] = poses_[i].position();
  robot_grid_.build(positions_, {}, body_radius_);
}

void KinematicWorld::step(double dt) {
  wall_presses_.clear();
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    const Eigen::Vector2d before = poses_[i].position();
    poses_[i] = integrate_unicycle(poses_[i], commands_[i], dt);
    if (arena_) stop_at_walls(i);
    velocity_[i] = (poses_[i].position() - before) / dt;
  }
  index_robots();
}

void KinematicWorld::stop_at_walls(std::size_t i) {
  const Domain& d = *arena_;
  Pose& p = poses_[i];
  // A centre already held outside (placed there) is pushed back only as far as the wall.
  auto hold = [&](double& v, double lo, double hi, int wall_lo, int wall_hi) {
    if (v < lo) {
      wall_presses_.push_back(
          {HitKind::robot, static_cast<int>(i), HitKind::wall, wall_lo, lo - v});
      v = lo;
    } else if (v > hi) {
      wall_presses_.push_back(
          {HitKind::robot, static_cast<int>(i), HitKind::wall, wall_hi, v - hi});
      v = hi;
    }
  };
  const double r = body_radius_;
  hold(p.x, d.xmin + r, d.xmax - r, 0, 1);
  hold(p.y, d.ymin + r, d.ymax - r, 2, 3);
}

namespace {
// Distance along a unit ray to a circle, if it is hit within max_range; 0 from inside.
std::optional<double> ray_circle(const Ray& ray, const Eigen::Vector2d& c, double radius) {
  const Eigen::Vector2d oc = ray.origin - c;
  const double cc = oc.squaredNorm() - radius * radius;
  if (cc <= 0.0) return 0.0;
  const double b = oc.dot(ray.direction);
  if (b >= 0.0) return std::nullopt;  // pointing away
  const double disc = b * b - cc;
  if (disc < 0.0) return std::nullopt;
  const double s = -b - std::sqrt(disc);
  if (s > ray.max_range) return std::nullopt;
  return s;
}
}  // namespace

void KinematicWorld::cast_rays(const std::vector<Ray>& rays, std::vector<RayHit>& hits) const {
  hits.assign(rays.size(), RayHit{});
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const Ray& ray = rays[k];
    RayHit& hit = hits[k];
    auto consider = [&hit](std::optional<double> s, HitKind kind, int id) {
      if (s && (!hit.range || *s < *hit.range)) {
        hit.range = s;
        hit.kind = kind;
        hit.id = id;
      }
    };
    // Candidates in increasing index, robots before obstacles: ties go as in a full scan.
    const Eigen::Vector2d end = ray.origin + ray.max_range * ray.direction;
    robot_grid_.along(ray.origin, end, 0.0, near_);
    for (std::size_t j : near_) {
      if (static_cast<int>(j) == ray.ignore_robot) continue;
      consider(ray_circle(ray, poses_[j].position(), body_radius_), HitKind::robot,
               static_cast<int>(j));
    }
    obstacle_grid_.along(ray.origin, end, 0.0, near_);
    for (std::size_t j : near_) {
      consider(ray_circle(ray, obstacles_[j].centre, obstacles_[j].radius), HitKind::obstacle,
               static_cast<int>(j));
    }
    if (arena_) {
      // The four walls seen from inside D: the boundary line each ray leaves D through.
      const Domain& d = *arena_;
      const Eigen::Vector2d& o = ray.origin;
      const Eigen::Vector2d& v = ray.direction;
      auto wall = [&](double dist, int id) {
        if (dist >= 0.0 && dist <= ray.max_range) consider(dist, HitKind::wall, id);
      };
      if (v.x() < 0.0) wall((d.xmin - o.x()) / v.x(), 0);
      if (v.x() > 0.0) wall((d.xmax - o.x()) / v.x(), 1);
      if (v.y() < 0.0) wall((d.ymin - o.y()) / v.y(), 2);
      if (v.y() > 0.0) wall((d.ymax - o.y()) / v.y(), 3);
    }
  }
}

std::vector<Contact> KinematicWorld::contacts() const {
  std::vector<Contact> out = wall_presses_;
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    robot_grid_.near(positions_[i], body_radius_, near_);
    for (std::size_t j : near_) {
      if (j <= i) continue;
      const double d = (poses_[i].position() - poses_[j].position()).norm();
      if (d < 2.0 * body_radius_) {
        out.push_back({HitKind::robot, static_cast<int>(i), HitKind::robot, static_cast<int>(j),
                       2.0 * body_radius_ - d});
      }
    }
    obstacle_grid_.near(positions_[i], body_radius_, near_);
    for (std::size_t j : near_) {
      const double d = (poses_[i].position() - obstacles_[j].centre).norm();
      const double reach = obstacles_[j].radius + body_radius_;
      if (d < reach) {
        out.push_back({HitKind::robot, static_cast<int>(i), HitKind::obstacle, static_cast<int>(j),
                       reach - d});
      }
    }
  }
  return out;
}

}  // namespace covsim
