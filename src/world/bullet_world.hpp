// The physical world: robots are rigid bodies in a Bullet dynamics world, obstacles static
// cylinders, the rear proximity fan Bullet ray tests, contacts Bullet's manifolds. Bullet
// lives in src/world/bullet_*.cpp and nowhere else; this header does not include it.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "covsim/core/mesh.hpp"
#include "covsim/world/world.hpp"

namespace covsim {

/// A driven chassis: the command is reached through bounded forces and torques, so mass and
/// inertia matter and a pushed robot resists. The motors' peak force is `peak` times what the
/// acceleration limit needs (m a_max), and no more than the tyres transmit (mu m g); their
/// peak torque is `peak` times I alpha_max; the wheels hold the chassis against sliding
/// sideways up to the traction force mu m g.
struct RobotDrive {
  double max_linear_acceleration = 1.0;   ///< m/s^2, speeding up or braking, whichever is larger
  double max_angular_acceleration = 1.0;  ///< rad/s^2
  double peak = 2.0;
  double traction = 0.8;  ///< mu, tyre on floor (the profile's traction)
};

/// A robot's body. The chassis mesh is scaled so that its largest distance from the z axis
/// is `radius`; its collision shape is the convex hull of the scaled vertices.
struct RobotBody {
  TriangleMesh chassis;
  double radius = 0.4;  ///< m
  double mass = 10.0;   ///< kg
  double friction = 0.5;
  std::optional<RobotDrive> drive;  ///< none: the unicycle command is imposed (ideal robot)
};

struct BulletConfig {
  double substep_hz = 240.0;  ///< at least this many fixed substeps per second: ceil(dt hz) a step
  bool walls = false;         ///< static walls on the boundary of D
  Domain domain;
  double wall_height = 0.5;  ///< m
};

class BulletWorld final : public World {
 public:
  BulletWorld(const std::vector<Pose>& poses, const RobotBody& body,
              const std::vector<Obstacle>& obstacles, const BulletConfig& config);
  ~BulletWorld() override;
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  std::size_t robot_count() const override;
  Pose pose(std::size_t robot) const override;
  Eigen::Vector2d velocity(std::size_t robot) const override;
  void set_command(std::size_t robot, const Command& c) override;
  /// At each fixed substep: an ideal robot's (u, omega) is imposed as a unicycle (velocity
  /// along the heading, yaw rate about z, no lateral slip); a driven robot's motors push
  /// towards it with bounded force and torque (see RobotDrive).
  void step(double dt) override;
  void cast_rays(const std::vector<Ray>& rays, std::vector<RayHit>& hits) const override;
  std::vector<Contact> contacts() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace covsim
