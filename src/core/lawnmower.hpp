// The planned-sweep baseline: Choset's boustrophedon cellular decomposition of D less the
// obstacles inflated by the robots' clearance (core/boustrophedon.hpp), lanes in each cell that
// end at the inflated obstacles instead of going round them, headland passes along D's edges
// and round each obstacle, the plan split among the robots in equal lengths of sweep, and a
// completion phase: a robot whose share is done is sent by the supervisor's waypoints to what
// is left uncovered and looks at it. The lane spacing and the sweep speed come from the sensing
// function itself, so that one pass along a lane covers every cell up to half a spacing away.
// The cone points forward, so a pass sees the cells beside and behind its start only in part;
// the end of a pass sees those beside and ahead of it in full. So the headlands are closed
// loops (their end sees their start), run along the lanes' ends, where half the lanes start,
// and the completion phase sees what the plan still misses (the ring between an obstacle's
// surface and its inflated circle, which only lanes ending there face).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "covsim/core/avoidance.hpp"
#include "covsim/core/boustrophedon.hpp"
#include "covsim/core/controller.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/rear_turn.hpp"
#include "covsim/core/sensing.hpp"
#include "covsim/core/supervisor.hpp"

namespace covsim {

/// What the lawnmower controller needs, from the scene (see each field).
struct LawnmowerParams {
  Domain domain;
  std::vector<Obstacle> obstacles;
  SensingParams sensing;
  double c_star = 0.7;              ///< coverage.c_star
  double margin = 1.1;              ///< one pass deposits margin x C* at the worst-placed cell
  double cruise_speed = 1.0;        ///< transit speed and the sweep speed's cap, m/s
  double heading_gain = 2.0;        ///< go-to-goal heading gain, 1/s
  double turn_rate = 1.0;           ///< the rear rule's in-place turn, rad/s
  double arrive_tolerance = 0.25;   ///< m: a lane's end or start counts as reached this near
  double lookahead = 1.0;           ///< m, the carrot's least distance ahead along the path
  double body_radius = 0.4;         ///< m: passes keep this plus a quarter metre from D's edges
  double obstacle_clearance = 3.5;  ///< m from an obstacle's surface to the inflated circle
  SupervisorParams completion;      ///< the completion phase's waypoints (scene: supervisor.*)
  std::uint64_t seed = 0;           ///< the completion's random picks
  /// The switching strategy against robots in the cone, with its hysteresis and wedge hold
  /// in safe mode.
  AvoidanceParams avoidance;
  /// The scene's safe mode: transit legs are guarded by the barrier alone, and the rear rule's
  /// refusal keeps the plan's command under the barrier (as the paper's controller does).
  bool safe_mode = false;
};

/// The integral over x of S(x, y) along the body-frame line at lateral offset y (m), by the
/// midpoint rule on `samples` points of x in [-R, R]. A robot driving straight at speed v
/// deposits this / v on a cell at offset y in one pass.
double lateral_exposure(const SensingParams& sp, double y, int samples = 800);

/// A lane spacing and the speed one pass at which covers every cell within half of it.
struct SweepDesign {
  double lane_spacing = 0.0;  ///< w, m
  double sweep_speed = 0.0;   ///< v, m/s
};

/// The fastest speed (capped at `cruise_speed`) at which one straight pass deposits at least
/// margin x C* at every lateral offset |y| <= half_width: min over |y| of lateral_exposure /
/// (margin C*), the minimum taken on `offsets` + 1 offsets evenly spaced in [0, half_width].
double sweep_speed(const SensingParams& sp, double half_width, double c_star, double margin,
                   double cruise_speed, int offsets = 300);

/// The spacing w and speed v = sweep_speed(w / 2) that maximise the swept area rate w v, over
/// w = 2 y_j for `offsets` offsets y_j evenly spaced in (0, R].
/// For R = 6, alpha = pi/6, C* = 0.7, margin 1.1, cruise 1 m/s: w = 2.08 m, v = 0.896 m/s
/// (the cone is narrow near its apex, where S is largest).
SweepDesign sweep_design(const SensingParams& sp, double c_star, double margin, double cruise_speed,
                         int offsets = 300);

/// A point of a robot's path. `sweep`: the segment that ends here is swept at the sweep speed
/// (false: a transit leg at the cruise speed, to a pass's start).
struct PathPoint {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  bool sweep = false;
};

/// The team's plan, independent of where the robots start.
struct LawnmowerPlan {
  bool lanes_along_x = true;  ///< lanes run along x (D's longer side); the slice sweeps along y
  SweepDesign design;         ///< the designed spacing (each cell's lanes are no farther apart)
  std::vector<Disc> discs;    ///< the obstacles inflated by obstacle_clearance, world frame
  /// Every pass in order, world frame: the headland along D's edges (inset by the larger of
  /// the body's clearance and 0.45 spacings, so that it sees D's edge and the lanes' ends), then
  /// the cells in depth-first order, each one's lanes boustrophedon (alternate directions) and
  /// before them the headland round each obstacle the cell borders, not yet rounded. The cells
  /// leave out the headland's band along the two edges parallel to the lanes. Each pass
  /// starts with sweep = false. Passes leave out what lies outside D's clearance or inside
  /// another inflated obstacle.
  std::vector<std::vector<PathPoint>> passes;
};

/// The plan for p, its decomposition done in the frame where the slice sweeps along x.
LawnmowerPlan plan_lawnmower(const LawnmowerParams& p);

/// The passes cut into `robots` consecutive shares of equal swept length (equal area, at the
/// lanes' spacing), each a path that starts with sweep = false. A pass cut in two is seen in
/// full: the first share's end sees the cells beside the second one's start.
std::vector<std::vector<PathPoint>> split_passes(const std::vector<std::vector<PathPoint>>& passes,
                                                 std::size_t robots);

/// Tracks each robot's share: a carrot `lookahead` ahead along the sweep (go-to-goal onto it at
/// the sweep speed), transit legs at the cruise speed round obstacles (along their inflated
/// circles), the switching strategy against the robots (not obstacles) in its cone of lower id
/// that are not idle (an idle robot gives way to every busy one). A pass's end, and a sweep
/// point where the path turns by more than 80 degrees (a headland's corner), must be reached
/// within arrive_tolerance, and the carrot does not look past them: past a right angle, the
/// point a fixed length of path ahead folds back onto the robot and holds it still.
/// Shares go to the robots that start near them (the least longest transit to the shares'
/// starts, then the least total, over every assignment for up to 8 robots; greedily beyond),
/// from the poses of the first begin_step.
/// Done with its share, a robot completes: the supervisor (its `completion` parameters; it
/// only follows the legs, the controller says when a robot is free) sends it to a waypoint
/// from which to see the nearest uncovered point; there it turns to face the point and holds
/// still until the point is covered and its footprint no longer progresses (or for the time
/// one pass's dose takes at that range, twice over), then it is sent on. With nothing left it
/// stays, labelled "done".
class LawnmowerController : public Controller {
 public:
  LawnmowerController(const LawnmowerParams& p, std::size_t robots);

  std::string name() const override { return "lawnmower"; }
  void begin_step(const TeamView& team) override;
  ControlOutput command(const RobotView& view) override;
  const Supervisor* supervisor() const override { return &completion_; }

  const LawnmowerPlan& plan() const { return plan_; }
  /// Robot i's share of the plan (empty before the first begin_step).
  const std::vector<PathPoint>& path(std::size_t i) const { return paths_[i]; }
  /// The index in path(i) of the point robot i heads for; path(i).size() once it is done.
  std::size_t next_point(std::size_t i) const { return next_[i]; }

 private:
  /// The nominal command along robot i's path, advancing its next point as it passes them.
  Command track(std::size_t i, const Pose& q, Eigen::Vector2d& target);
  /// Robot i is done with its share and has nowhere to go.
  bool idle(std::size_t i) const;
  /// Which robots done with their share are free for a new waypoint at t.
  std::vector<std::size_t> free_robots(const TeamView& team);

  LawnmowerParams p_;
  LawnmowerPlan plan_;
  std::vector<std::vector<PathPoint>> shares_;
  std::vector<std::vector<PathPoint>> paths_;
  std::vector<std::size_t> next_;
  std::vector<Neighbour> robots_in_view_;
  RearTurnMemory rear_turns_;
  Supervisor completion_;
  /// Completion: robot i looks at its target since look_from_[i] (s); < 0: it does not.
  std::vector<double> look_from_;
  std::vector<bool> on_leg_;
  std::vector<double> last_send_;  ///< when robot i was last free and sent (s)
  double look_limit_ = 0.0;        ///< s
  bool planned_ = false;
};

}  // namespace covsim
