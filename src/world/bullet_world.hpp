// The physical world: robots are rigid bodies in a Bullet dynamics world, obstacles static
// cylinders, the rear proximity fan Bullet ray tests, contacts Bullet's manifolds. Bullet
// lives in src/world/bullet_*.cpp and nowhere else; this header does not include it.
#pragma once

#include <memory>
#include <vector>

#include "core/mesh.hpp"
#include "world/world.hpp"

namespace covsim {

/// A robot's body. The chassis mesh is scaled so that its largest distance from the z axis
/// is `radius`; its collision shape is the convex hull of the scaled vertices.
struct RobotBody {
  TriangleMesh chassis;
  double radius = 0.4;  ///< m
  double mass = 10.0;   ///< kg
  double friction = 0.5;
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
  /// Applies every robot's (u, omega) as a unicycle (velocity along the heading, yaw rate
  /// about z, no lateral slip) at each fixed substep of the step.
  void step(double dt) override;
  void cast_rays(const std::vector<Ray>& rays, std::vector<RayHit>& hits) const override;
  std::vector<Contact> contacts() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace covsim
