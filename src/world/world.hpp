// The physical world behind one interface: poses, commands, stepping, ray casts, contacts.
// The kinematic world implements it here; the Bullet world implements the same interface.
#pragma once

#include <optional>
#include <vector>

#include "covsim/core/coverage_law.hpp"
#include "covsim/core/geometry.hpp"

namespace covsim {

struct RayHit {
  std::optional<double> range;  ///< metres from the ray's origin, none when nothing in range
  HitKind kind = HitKind::none;
  int id = -1;  ///< robot or obstacle index
};

/// A ray from `origin` along `direction` (unit), at most `max_range` long, ignoring robot
/// `ignore_robot` (the caster itself).
struct Ray {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  double max_range = 1.0;
  int ignore_robot = -1;
};

/// Two bodies that interpenetrate (depth > 0).
struct Contact {
  HitKind kind_a = HitKind::robot;
  int a = -1;
  HitKind kind_b = HitKind::robot;
  int b = -1;
  double depth = 0.0;  ///< penetration, metres (>= 0)
};

class World {
 public:
  virtual ~World() = default;

  virtual std::size_t robot_count() const = 0;
  virtual Pose pose(std::size_t robot) const = 0;
  /// World-frame planar velocity of a robot over the last step, m/s.
  virtual Eigen::Vector2d velocity(std::size_t robot) const = 0;
  /// Holds (u, omega) for the next step.
  virtual void set_command(std::size_t robot, const Command& c) = 0;
  /// Advances by dt seconds.
  virtual void step(double dt) = 0;
  /// All rays of a step in one call; hits[i] answers rays[i].
  virtual void cast_rays(const std::vector<Ray>& rays, std::vector<RayHit>& hits) const = 0;
  /// Contacts after the last step.
  virtual std::vector<Contact> contacts() const = 0;
};

}  // namespace covsim
