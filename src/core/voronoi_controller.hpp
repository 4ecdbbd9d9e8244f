// The Voronoi baseline: coverage inside each robot's Voronoi cell as in J. Cortes, S. Martinez,
// T. Karatas and F. Bullo, "Coverage control for mobile sensing networks", IEEE Trans. Robotics
// and Automation 20(2), 2004: each robot moves to the centroid of its cell (Lloyd's step),
// here weighted by the density still to cover, phi = max(0, C* - Q) of the global map, so the
// centroids follow the uncovered area as it shrinks. The robots keep the scene's cone and
// avoid each other and the obstacles by the paper's switching strategy with its rear rule.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/avoidance.hpp"
#include "core/controller.hpp"
#include "core/rear_turn.hpp"
#include "core/sensing.hpp"
#include "core/uncovered_search.hpp"

namespace covsim {

struct VoronoiParams {
  SensingParams sensing;
  std::vector<Obstacle> obstacles;
  AvoidanceParams avoidance;
  bool safe_mode = false;
  double cruise_speed = 1.0;        ///< m/s
  double heading_gain = 2.0;        ///< 1/s
  double turn_rate = 1.0;           ///< rad/s, the rear rule's turn
  double obstacle_clearance = 3.5;  ///< m from an obstacle's surface, the detour round it
  double min_region_area = 0.05;  ///< m^2; smaller uncovered patches are not aimed at
  /// s between two computations of the cells and their centroids (Lloyd's step is a discrete
  /// one; a pass over D every step would cost more than the rest of the step).
  double period = 0.1;
};

/// The centroid of each robot's Voronoi cell (the cells of D nearest to it, ties to the lower
/// index) weighted by phi = max(0, C* - Q) of `map`; none for a cell without uncovered mass.
std::vector<std::optional<Eigen::Vector2d>> weighted_centroids(const CoverageMap& map,
                                                               const std::vector<Pose>& poses);

/// Go-to-goal that stops `distance` short of `goal` facing it, so that a forward cone sees it:
/// e = |goal - q| - distance; u = min(speed, e) cos(error) when e > 0 (turning on the spot
/// while the goal is behind), else max(-speed, e) cos(error), which backs away from a goal
/// ahead and drives away from one behind; omega = gain error.
Command look_at(const Pose& q, const Eigen::Vector2d& goal, double distance, double speed,
                double gain);

class VoronoiController : public Controller {
 public:
  VoronoiController(const VoronoiParams& p, std::size_t robots);

  std::string name() const override { return "voronoi"; }
  void begin_step(const TeamView& team) override;
  ControlOutput command(const RobotView& view) override;

  /// Robot i's goal as of the last computation: the uncovered cell of its Voronoi cell nearest
  /// to the cell's weighted centroid (the centroid itself when that is uncovered), or the
  /// nearest uncovered cell of D when its cell has none.
  std::optional<Eigen::Vector2d> goal(std::size_t i) const { return goals_[i]; }

 private:
  VoronoiParams p_;
  std::vector<std::optional<Eigen::Vector2d>> goals_;
  std::vector<bool> fallback_;  ///< its cell has no uncovered mass: goal is the nearest cell
  double next_at_ = 0.0;
  UncoveredSearch search_;
  bool search_sized_ = false;
  RearTurnMemory rear_turns_;
};

}  // namespace covsim
