// The planned-sweep baseline: a boustrophedon (lawnmower) plan over D (Choset 2000), its lanes
// split among the robots in contiguous strips (as in Rekleitis et al. 2008), and a controller
// that tracks each robot's plan. The lane spacing and the sweep speed come from the sensing
// function itself, so that one pass along a lane covers every cell up to half a spacing away.
// The cone points forward, so a pass sees the cells beside its start only in part (those
// within |y| cot(alpha) ahead of it not at all): there the plan relies on the neighbour lanes
// and on the transits along D's edge that look ahead at later lanes' starts. On 20 x 20 m with
// the default cone that leaves E = 4.1 % (one robot) and 6.4 % (two) when the plan is done,
// all of it near the first lanes' starts of each strip and the outer side of its last lane.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "core/avoidance.hpp"
#include "core/controller.hpp"
#include "core/geometry.hpp"
#include "core/rear_turn.hpp"
#include "core/sensing.hpp"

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
  double body_radius = 0.4;         ///< m: lanes keep this plus a quarter metre from D's edges
  double obstacle_clearance = 3.5;  ///< m from an obstacle's surface to the paths round it
  AvoidanceParams avoidance;        ///< the switching strategy against robots in the cone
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

/// One robot's share of the lanes: lanes [first, first + count), and the band of D's across
/// extent [lo, hi] (m) that they cover.
struct Strip {
  std::size_t first = 0;
  std::size_t count = 0;
  double lo = 0.0;
  double hi = 0.0;
};

/// The lanes over D, independent of where the robots start.
struct LaneLayout {
  bool along_x = true;  ///< lanes run along x (D's longer side), spaced in y; else the converse
  SweepDesign design;   ///< the actual spacing (<= the designed w) and the sweep speed for it
  double start = 0.0;   ///< lanes' along-coordinate span [start, end], m (D's edges less
  double end = 0.0;     ///< body_radius plus a quarter metre)
  std::vector<double> lanes;  ///< each lane's across coordinate, increasing, m
  std::vector<Strip> strips;  ///< one per robot, in increasing across order
};

/// Lanes along D's longer side, as many as the designed spacing needs (and at least one per
/// robot), evenly spaced with the outer ones half a spacing inside D's edges (or the body's
/// clearance from them, if that is more); strips of contiguous lanes whose counts differ by
/// at most one.
LaneLayout lay_out_lanes(const LawnmowerParams& p, std::size_t robots);

/// A point of a robot's path. `sweep`: the segment that ends here is swept at the sweep speed
/// (false: a transit leg at the cruise speed, to a lane's start).
struct PathPoint {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  bool sweep = false;
};

/// One lane as a polyline in the direction of increasing along-coordinate (the first point is
/// its start, with sweep = false). Where the lane passes within radius + obstacle_clearance of
/// an obstacle's centre it goes round on that circle's arc (points on a circle just outside
/// it, so that the chords between them stay outside), on the side of `prefer_side` (+1: the
/// larger across coordinate, -1: the smaller, 0: the lane's own side) if that arc stays in D.
/// Points outside D's lane bounds or inside another inflated obstacle are left out.
std::vector<PathPoint> lane_path(const LawnmowerParams& p, const LaneLayout& lay, std::size_t lane,
                                 int prefer_side);

/// The path of the robot given `strip`: its strip's lanes boustrophedon (alternate
/// directions) from the start (lowest along-coordinate) of its first lane, as every robot of
/// the team does; detours on the side of the lane's neighbour in the same strip when it has
/// only one.
std::vector<PathPoint> strip_path(const LawnmowerParams& p, const LaneLayout& lay,
                                  const Strip& strip);

/// Tracks each robot's path: a carrot `lookahead` ahead along the sweep (go-to-goal onto it at
/// the sweep speed), transit legs at the cruise speed round obstacles (via_point), the
/// switching strategy against robots (not obstacles) in its cone; stops for good at the end,
/// with the label "done" (mode coverage). A lane's end, and a sweep point where the path turns
/// by more than 80 degrees (a detour round an obstacle's far side enters and leaves its arc
/// turning back), must be reached within arrive_tolerance, and the carrot does not look past
/// them: past a right angle, the point a fixed length of path ahead folds back onto the robot
/// and holds it still.
/// Strips go to robots in the order of their initial across coordinates (ties by id), from the
/// poses of the first begin_step.
class LawnmowerController : public Controller {
 public:
  LawnmowerController(const LawnmowerParams& p, std::size_t robots);

  std::string name() const override { return "lawnmower"; }
  void begin_step(const TeamView& team) override;
  ControlOutput command(const RobotView& view) override;

  const LaneLayout& layout() const { return layout_; }
  /// Robot i's path (empty before the first begin_step).
  const std::vector<PathPoint>& path(std::size_t i) const { return paths_[i]; }
  /// The index in path(i) of the point robot i heads for; path(i).size() once it is done.
  std::size_t next_point(std::size_t i) const { return next_[i]; }

 private:
  /// The nominal command along robot i's path, advancing its next point as it passes them.
  Command track(std::size_t i, const Pose& q, Eigen::Vector2d& target);

  LawnmowerParams p_;
  LaneLayout layout_;
  std::vector<std::vector<PathPoint>> paths_;
  std::vector<std::size_t> next_;
  std::vector<Neighbour> robots_in_view_;
  RearTurnMemory rear_turns_;
  bool planned_ = false;
};

}  // namespace covsim
