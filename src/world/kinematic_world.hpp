// A world without physics: each robot integrates the unicycle exactly for constant (u, omega)
// over a step; robots are discs and obstacles circles for ray casts and contacts.
#pragma once

#include <vector>

#include "core/disc_grid.hpp"
#include "core/unicycle.hpp"
#include "world/world.hpp"

namespace covsim {

class KinematicWorld final : public World {
 public:
  KinematicWorld(std::vector<Pose> poses, double body_radius, std::vector<Obstacle> obstacles);

  std::size_t robot_count() const override { return poses_.size(); }
  Pose pose(std::size_t robot) const override { return poses_[robot]; }
  Eigen::Vector2d velocity(std::size_t robot) const override { return velocity_[robot]; }
  void set_command(std::size_t robot, const Command& c) override { commands_[robot] = c; }
  void step(double dt) override;
  void cast_rays(const std::vector<Ray>& rays, std::vector<RayHit>& hits) const override;
  std::vector<Contact> contacts() const override;

 private:
  // Pitch of the robot and obstacle grids, m: about a rear ray's length.
  static constexpr double kGridCell = 4.0;
  void index_robots();

  std::vector<Pose> poses_;
  std::vector<Eigen::Vector2d> velocity_;
  std::vector<Command> commands_;
  double body_radius_;
  std::vector<Obstacle> obstacles_;
  std::vector<Eigen::Vector2d> positions_;
  DiscGrid robot_grid_;
  DiscGrid obstacle_grid_;
  mutable std::vector<std::size_t> near_;  // scratch of the const queries
};

}  // namespace covsim
