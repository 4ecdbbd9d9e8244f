// The Voronoi baseline: coverage inside each robot's Voronoi cell as in J. Cortes, S. Martinez,
// T. Karatas and F. Bullo, "Coverage control for mobile sensing networks", IEEE Trans. Robotics
// and Automation 20(2), 2004: each robot moves to the centroid of its cell (Lloyd's step),
// here weighted by the density still to cover, phi = max(0, C* - Q) of the global map, so the
// centroids follow the uncovered area as it shrinks. A centroid on covered ground is projected
// onto the uncovered cells of the cell, as A. Breitenmoser et al., "Voronoi coverage of
// non-convex environments with a group of networked robots", ICRA 2010, project one that leaves
// a non-convex cell. The robots keep the scene's cone, look at their goal from a viewpoint, and
// avoid each other and the obstacles by the paper's switching strategy with its rear rule.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "covsim/core/avoidance.hpp"
#include "covsim/core/controller.hpp"
#include "covsim/core/rear_turn.hpp"
#include "covsim/core/sensing.hpp"
#include "covsim/core/uncovered_search.hpp"

namespace covsim {

struct VoronoiParams {
  Domain domain;
  SensingParams sensing;
  std::vector<Obstacle> obstacles;
  AvoidanceParams avoidance;
  bool safe_mode = false;
  double cruise_speed = 1.0;        ///< m/s
  double heading_gain = 2.0;        ///< 1/s
  double turn_rate = 1.0;           ///< rad/s, the rear rule's turn
  double obstacle_clearance = 3.5;  ///< m from an obstacle's surface: viewpoints, detours
  double edge_clearance = 1.0;      ///< m: viewpoints at least this far inside D
  double arrive_tolerance = 0.25;   ///< m: at its viewpoint, it turns to face the goal
  double min_region_area = 0.05;    ///< m^2; smaller uncovered patches are not aimed at
  /// A viewpoint must see its goal past every obstacle (sensing.occlusion; make_controller
  /// sets it from the scene).
  bool line_of_sight = false;
  /// s between two computations of the cells and their centroids (Lloyd's step is a discrete
  /// one; a pass over D every step would cost more than the rest of the step).
  double period = 0.1;
};

/// The centroid of each robot's Voronoi cell (the cells of D nearest to it, ties to the lower
/// index) weighted by phi = max(0, C* - Q) of `map`; none for a cell without uncovered mass.
std::vector<std::optional<Eigen::Vector2d>> weighted_centroids(const CoverageMap& map,
                                                               const std::vector<Pose>& poses);

/// Where a forward cone sees `goal` from: the point at `distance` from it nearest to `from`
/// (24 directions, nearest first) that lies at least `margin` inside D and `clearance` off every
/// obstacle surface, and with `line_of_sight` sees the goal past every obstacle; then the same
/// at 1.5 `distance` (one at the edge of D or next to an obstacle may have none nearer); none
/// if neither has one.
std::optional<Eigen::Vector2d> viewpoint(const Domain& d, const std::vector<Obstacle>& obstacles,
                                         const Eigen::Vector2d& goal, const Eigen::Vector2d& from,
                                         double distance, double margin, double clearance,
                                         bool line_of_sight = false);

class VoronoiController : public Controller {
 public:
  VoronoiController(const VoronoiParams& p, std::size_t robots);

  std::string name() const override { return "voronoi"; }
  void begin_step(const TeamView& team) override;
  ControlOutput command(const RobotView& view) override;

  /// Robot i's goal as of the last computation: the uncovered cell of its Voronoi cell nearest
  /// to the cell's weighted centroid (the centroid itself when that is uncovered), or the
  /// nearest uncovered cell of D when its cell has none; when only specks below
  /// min_region_area are left in D, the nearest speck of its cell, else of D.
  std::optional<Eigen::Vector2d> goal(std::size_t i) const { return goals_[i]; }

 private:
  VoronoiParams p_;
  std::vector<std::optional<Eigen::Vector2d>> goals_;
  /// Its cell has no uncovered region to aim at: its goal is the nearest uncovered cell of D.
  std::vector<bool> fallback_;
  double next_at_ = 0.0;
  UncoveredSearch search_;
  UncoveredSearch specks_;  ///< every uncovered cell, for the end: regions of any size
  bool search_sized_ = false;
  RearTurnMemory rear_turns_;
};

}  // namespace covsim
