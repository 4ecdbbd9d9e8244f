// A world without physics: each robot integrates the unicycle exactly for constant (u, omega)
// over a step; robots are discs and obstacles circles for ray casts and contacts. With an
// arena, D's boundary is a wall as in the Bullet world: a body that would cross it stops
// against it (its centre held a body radius inside), rays hit it, and the press is a contact.
#pragma once

#include <optional>
#include <vector>

#include "covsim/core/disc_grid.hpp"
#include "covsim/core/unicycle.hpp"
#include "covsim/world/world.hpp"

namespace covsim {

class KinematicWorld final : public World {
 public:
  /// `arena`: D, walled on its four sides (ids 0 x-min, 1 x-max, 2 y-min, 3 y-max, as the
  /// Bullet world numbers them); none: an open plane.
  KinematicWorld(std::vector<Pose> poses, double body_radius, std::vector<Obstacle> obstacles,
                 std::optional<Domain> arena = std::nullopt);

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
  // Holds robot i's centre a body radius inside the walls; records the press as a contact.
  void stop_at_walls(std::size_t i);

  std::vector<Pose> poses_;
  std::vector<Eigen::Vector2d> velocity_;
  std::vector<Command> commands_;
  double body_radius_;
  std::vector<Obstacle> obstacles_;
  std::optional<Domain> arena_;
  std::vector<Contact> wall_presses_;  // of the last step
  std::vector<Eigen::Vector2d> positions_;
  DiscGrid robot_grid_;
  DiscGrid obstacle_grid_;
  mutable std::vector<std::size_t> near_;  // scratch of the const queries
};

}  // namespace covsim
