#include "world/kinematic_world.hpp"

#include <cmath>

namespace covsim {

KinematicWorld::KinematicWorld(std::vector<Pose> poses, double body_radius,
                               std::vector<Obstacle> obstacles)
    : poses_(std::move(poses)),
      velocity_(poses_.size(), Eigen::Vector2d::Zero()),
      commands_(poses_.size()),
      body_radius_(body_radius),
      obstacles_(std::move(obstacles)),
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
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    const Pose next = integrate_unicycle(poses_[i], commands_[i], dt);
    velocity_[i] = (next.position() - poses_[i].position()) / dt;
    poses_[i] = next;
  }
  index_robots();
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
  }
}

std::vector<Contact> KinematicWorld::contacts() const {
  std::vector<Contact> out;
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
