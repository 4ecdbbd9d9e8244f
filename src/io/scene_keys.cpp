// The table of scene keys, and what comes from it alone: allowed names, the reference
// document and the defaults file.
#include "io/scene_keys.hpp"

#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/scene_table.hpp"
#include "io/yaml_fields.hpp"

namespace covsim {
namespace scene_table {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range open(double lo, double hi) { return {lo, hi, true, true}; }
const Range kNone{};

// get/set pairs for a Scene member of each plain kind.
#define COVSIM_NUMBER(member) \
  [](const Scene& s) {        \
    Value v;                  \
    v.number = s.member;      \
    return v;                 \
  },                          \
      [](Scene& s, const Value& v) { s.member = v.number; }
#define COVSIM_INTEGER(member) \
  [](const Scene& s) {         \
    Value v;                   \
    v.integer = s.member;      \
    return v;                  \
  },                           \
      [](Scene& s, const Value& v) { s.member = static_cast<decltype(s.member)>(v.integer); }
#define COVSIM_BOOL(member) \
  [](const Scene& s) {      \
    Value v;                \
    v.flag = s.member;      \
    return v;               \
  },                        \
      [](Scene& s, const Value& v) { s.member = v.flag; }
#define COVSIM_OPTIONAL(member) \
  [](const Scene& s) {          \
    Value v;                    \
    v.maybe = s.member;         \
    return v;                   \
  },                            \
      [](Scene& s, const Value& v) { s.member = v.maybe; }
#define COVSIM_ENUM(member, type)                  \
  [](const Scene& s) {                             \
    Value v;                                       \
    v.choice = static_cast<std::size_t>(s.member); \
    return v;                                      \
  },                                               \
      [](Scene& s, const Value& v) { s.member = static_cast<type>(v.choice); }
#define COVSIM_TEXT(member) \
  [](const Scene& s) {      \
    Value v;                \
    v.text = s.member;      \
    return v;               \
  },                        \
      [](Scene& s, const Value& v) { s.member = v.text; }

// A drive field of the profile: written for wheeled profiles only (the ideal profile refuses
// them), read as an override of the profile's value.
#define COVSIM_DRIVE(field)                          \
  [](const Scene& s) {                               \
    Value v;                                         \
    if (!s.profile.ideal) v.maybe = s.profile.field; \
    return v;                                        \
  },                                                 \
      [](Scene& s, const Value& v) {                 \
        if (v.maybe) s.profile.field = *v.maybe;     \
      }

std::vector<const char*> profile_names() {
  std::vector<const char*> out;
  for (const RobotProfile& p : builtin_profiles()) out.push_back(p.name.c_str());
  return out;
}

std::vector<Key> make_keys() {
  const Range length = open_closed(0.0, kMaxLength);
  const Range gain = open_closed(0.0, kMaxGain);
  const Range speed = open_closed(0.0, kMaxSpeed);
  const Range time = open_closed(0.0, kMaxTime);
  const Range pixels = closed(16, 8192);
  return {
      // ---- the run ----
      {"name",
       Kind::name,
       kNone,
       "",
       "output folder name: letters, digits, '_', '-' and '.'",
       {},
       COVSIM_TEXT(name),
       "the file's stem"},
      {"seed",
       Kind::seed,
       kNone,
       "",
       "random seed (placement, supervisor), 0 to 2^64 - 1",
       {},
       [](const Scene& s) {
         Value v;
         v.text = std::to_string(s.seed);
         return v;
       },
       nullptr},
      {"mode",
       Kind::choice,
       kNone,
       "",
       "paper: the paper's controller alone; safe: with the safety layer",
       {"paper", "safe"},
       COVSIM_ENUM(mode, ControlMode)},
      {"controller",
       Kind::choice,
       kNone,
       "",
       "paper: law (11), the switching strategy and the supervisor; isotropic: the same on a "
       "disk footprint of the cone's area (baseline); lawnmower: lanes over the boustrophedon "
       "cells, headlands, equal shares among the robots, then the supervisor's waypoints to "
       "what is left (baseline); voronoi: each robot to the centroid of its Voronoi cell "
       "weighted by the coverage still missing, max(0, C* - Q) (baseline)",
       {"paper", "isotropic", "lawnmower", "voronoi"},
       COVSIM_ENUM(controller, ControllerKind)},
      {"world",
       Kind::choice,
       kNone,
       "",
       "bullet: rigid bodies; kinematic: exact unicycles, no physics",
       {"bullet", "kinematic"},
       [](const Scene& s) {
         Value v;
         v.choice = s.world == WorldKind::bullet ? 0 : 1;
         return v;
       },
       [](Scene& s, const Value& v) {
         s.world = v.choice == 0 ? WorldKind::bullet : WorldKind::kinematic;
       }},
      {"stop_when_covered",
       Kind::boolean,
       kNone,
       "",
       "end the run once E <= covered_threshold",
       {},
       COVSIM_BOOL(stop_when_covered)},
      {"covered_threshold",
       Kind::number,
       open(0, 1),
       "",
       "E at which D counts as covered",
       {},
       COVSIM_NUMBER(covered_threshold)},
      // ---- the domain, grid and time ----
      {"domain.min",
       Kind::point,
       closed(-kMaxCoordinate, kMaxCoordinate),
       "m",
       "lower-left corner of D [x, y]",
       {},
       [](const Scene& s) {
         Value v;
         v.numbers = {s.domain.xmin, s.domain.ymin};
         return v;
       },
       nullptr,
       nullptr,
       "[0, 0]",
       true},
      {"domain.max",
       Kind::point,
       closed(-kMaxCoordinate, kMaxCoordinate),
       "m",
       "upper-right corner of D [x, y]",
       {},
       [](const Scene& s) {
         Value v;
         v.numbers = {s.domain.xmax, s.domain.ymax};
         return v;
       },
       nullptr,
       nullptr,
       "[25, 25]",
       true},
      {"grid.resolution",
       Kind::number,
       open_closed(0, kMaxCoordinate),
       "m",
       "cell size h; D's sides must be multiples of it",
       {},
       COVSIM_NUMBER(grid_resolution),
       nullptr,
       "0.05",
       true},
      {"time.dt",
       Kind::number,
       open_closed(0, 1),
       "s",
       "control step",
       {},
       COVSIM_NUMBER(dt),
       nullptr,
       "0.01",
       true},
      {"time.duration",
       Kind::number,
       time,
       "s",
       "simulated time, a whole number of steps",
       {},
       COVSIM_NUMBER(duration),
       nullptr,
       "100",
       true},
      // ---- sensing and control ----
      {"sensing.range",
       Kind::number,
       length,
       "m",
       "R, the sensing (and camera) range",
       {},
       COVSIM_NUMBER(sensing.R)},
      {"sensing.half_angle",
       Kind::angle,
       open(0, kPi / 2),
       "rad",
       "alpha, half the sensing cone's angle",
       {},
       COVSIM_NUMBER(sensing.alpha)},
      {"sensing.occlusion",
       Kind::boolean,
       kNone,
       "",
       "a cell counts for a robot only where the segment from its camera to the cell misses "
       "every obstacle (the camera sees it)",
       {},
       COVSIM_BOOL(occlusion)},
      {"sensing.occluded_by_robots",
       Kind::boolean,
       kNone,
       "",
       "with sensing.occlusion: other robots' bodies block the view too",
       {},
       COVSIM_BOOL(occluded_by_robots)},
      {"coverage.c_star",
       Kind::number,
       open_closed(0, 1e4),
       "",
       "C*, the coverage level to reach",
       {},
       COVSIM_NUMBER(coverage.c_star)},
      {"coverage.k_u",
       Kind::number,
       gain,
       "",
       "gain of u in law (11)",
       {},
       COVSIM_NUMBER(coverage.k_u)},
      {"coverage.k_omega",
       Kind::number,
       gain,
       "",
       "gain of omega in law (11)",
       {},
       COVSIM_NUMBER(coverage.k_omega)},
      {"coverage.map",
       Kind::choice,
       kNone,
       "",
       "map of the law: own (Q_i, the paper) or global (Q)",
       {"own", "global"},
       COVSIM_ENUM(law_map, LawMap)},
      {"avoidance.r",
       Kind::number,
       length,
       "m",
       "r, the safety radius",
       {},
       COVSIM_NUMBER(avoidance.r)},
      {"avoidance.detection_radius",
       Kind::derived_number,
       length,
       "m",
       "R_d, where avoidance starts; > r",
       {},
       COVSIM_NUMBER(avoidance.R_d),
       "sensing.range"},
      {"avoidance.beta",
       Kind::derived_angle,
       open(0, kPi / 2),
       "rad",
       "beta of the switching strategy; < alpha",
       {},
       COVSIM_NUMBER(avoidance.beta),
       "sensing.half_angle / 2"},
      {"avoidance.k_i",
       Kind::k_i,
       speed,
       "m/s",
       "backing-away speed: paper (k_i_margin x bound (27a)), tight (k_i_margin x the tight "
       "bound, about a tenth of (27a)) or a number",
       {},
       [](const Scene& s) {
         Value v;
         v.number = s.avoidance.k_i;
         if (s.k_i_rule == KiRule::paper) v.text = "paper";
         if (s.k_i_rule == KiRule::tight) v.text = "tight";
         return v;
       },
       nullptr,
       "paper"},
      {"avoidance.k_i_margin",
       Kind::number,
       open_closed(0, 100),
       "",
       "k_i = this x the bound of the paper or tight rule",
       {},
       COVSIM_NUMBER(k_i_margin)},
      {"avoidance.obstacles",
       Kind::choice,
       kNone,
       "",
       "surface: an obstacle limits the speed towards its surface, u cos(phi) <= "
       "obstacle_gain (gap - r), so cones may point at it; paper: an obstacle in the cone "
       "nearer than R_d is a neighbour to back away from",
       {"surface", "paper"},
       [](const Scene& s) {
         Value v;
         v.choice = s.avoidance.obstacles_as_neighbours ? 1 : 0;
         return v;
       },
       [](Scene& s, const Value& v) { s.avoidance.obstacles_as_neighbours = v.choice == 1; }},
      {"avoidance.safe_guard",
       Kind::choice,
       kNone,
       "",
       "safe mode: what guards a covering robot besides the safety layer; barrier: nothing (the "
       "layer alone, as on supervisor legs); strategy: the paper's switching strategy and rear "
       "rule too, under the layer (its cases chatter at a barrier's edge)",
       {"barrier", "strategy"},
       [](const Scene& s) {
         Value v;
         v.choice = s.avoidance.strategy_in_safe_mode ? 1 : 0;
         return v;
       },
       [](Scene& s, const Value& v) { s.avoidance.strategy_in_safe_mode = v.choice == 1; }},
      {"avoidance.perception",
       Kind::choice,
       kNone,
       "",
       "where the switching strategy's forward-cone neighbours come from: poses (ground "
       "truth) or camera (each robot's rendered depth and body-id images; needs rendering)",
       {"poses", "camera"},
       COVSIM_ENUM(perception, PerceptionSource)},
      {"avoidance.perception_rate",
       Kind::number,
       open_closed(0, 1e4),
       "frames/s",
       "camera perception frames a simulated second (at most 1 / dt); detections hold between",
       {},
       COVSIM_NUMBER(perception_rate)},
      {"avoidance.hysteresis",
       Kind::number,
       closed(0.0, kMaxLength),
       "m",
       "safe mode with safe_guard: strategy: a robot backing away keeps backing until its "
       "neighbours are this much beyond detection_radius (0: none, as in paper mode, which never "
       "has any)",
       {},
       COVSIM_NUMBER(avoidance.hysteresis)},
      {"avoidance.wedge_hold",
       Kind::number,
       closed(0.0, 60.0),
       "s",
       "safe mode with safe_guard: strategy: a robot whose backing was refused (something behind "
       "it) stays on the law under the barrier this long before it backs away again (0: none)",
       {},
       COVSIM_NUMBER(avoidance.wedge_hold)},
      {"avoidance.obstacle_gain",
       Kind::number,
       gain,
       "1/s",
       "surface rule: how fast the allowed approach speed falls with the gap to r",
       {},
       COVSIM_NUMBER(avoidance.obstacle_gain)},
      {"safety.margin",
       Kind::number,
       closed(0, kMaxLength),
       "m",
       "extra distance the barrier keeps beyond r",
       {},
       COVSIM_NUMBER(safety.margin)},
      {"safety.gamma",
       Kind::number,
       gain,
       "1/s",
       "how fast the barrier lets a pair close in",
       {},
       COVSIM_NUMBER(safety.gamma)},
      {"safety.lookahead",
       Kind::number,
       open_closed(0, 10),
       "m",
       "l: the barrier acts on a point this far ahead of the axle, so it steers as well as brakes",
       {},
       COVSIM_NUMBER(safety.lookahead)},
      {"safety.deadlock_speed",
       Kind::number,
       speed,
       "m/s",
       "a robot held by a barrier below this look-ahead speed while it wants to move is stuck",
       {},
       COVSIM_NUMBER(safety.deadlock_speed)},
      {"safety.deadlock_time",
       Kind::number,
       time,
       "s",
       "stuck this long: the deadlock rule turns its wish to the right",
       {},
       COVSIM_NUMBER(safety.deadlock_time)},
      {"safety.escape_time",
       Kind::number,
       time,
       "s",
       "how long the deadlock rule keeps the wish turned",
       {},
       COVSIM_NUMBER(safety.escape_time)},
      {"safety.escape_angle",
       Kind::angle,
       open(0, kPi),
       "rad",
       "how far the deadlock rule turns the wish to the right",
       {},
       COVSIM_NUMBER(safety.escape_angle)},
      {"supervisor.enabled",
       Kind::boolean,
       kNone,
       "",
       "false: only watch for the first stall",
       {},
       COVSIM_BOOL(supervisor.enabled)},
      {"supervisor.stall_rate",
       Kind::number,
       closed(0, kMaxGain),
       "1/s",
       "|dE/dt| below this over window is a stall",
       {},
       COVSIM_NUMBER(supervisor.stall_rate)},
      {"supervisor.window",
       Kind::number,
       time,
       "s",
       "time over which a stall is judged",
       {},
       COVSIM_NUMBER(supervisor.window)},
      {"supervisor.obstacle_clearance",
       Kind::number,
       length,
       "m",
       "least distance of a waypoint from an obstacle",
       {},
       COVSIM_NUMBER(supervisor.obstacle_clearance)},
      {"supervisor.waypoint_separation",
       Kind::number,
       length,
       "m",
       "least distance between two robots' waypoints",
       {},
       COVSIM_NUMBER(supervisor.waypoint_separation)},
      {"supervisor.arrive_tolerance",
       Kind::number,
       length,
       "m",
       "distance at which a waypoint is reached",
       {},
       COVSIM_NUMBER(supervisor.arrive_tolerance)},
      {"supervisor.cruise_speed",
       Kind::number,
       speed,
       "m/s",
       "speed of the leg to a waypoint",
       {},
       COVSIM_NUMBER(supervisor.cruise_speed)},
      {"supervisor.heading_gain",
       Kind::number,
       gain,
       "1/s",
       "heading gain of the leg to a waypoint",
       {},
       COVSIM_NUMBER(supervisor.heading_gain)},
      {"supervisor.turn_rate",
       Kind::number,
       speed,
       "rad/s",
       "in-place turn after arriving",
       {},
       COVSIM_NUMBER(supervisor.turn_rate)},
      {"supervisor.give_up_progress",
       Kind::number,
       length,
       "m",
       "progress expected within give_up_time",
       {},
       COVSIM_NUMBER(supervisor.give_up_progress)},
      {"supervisor.give_up_time",
       Kind::number,
       time,
       "s",
       "a waypoint is abandoned after this without progress",
       {},
       COVSIM_NUMBER(supervisor.give_up_time)},
      {"supervisor.min_region_area",
       Kind::number,
       open_closed(0, kMaxCoordinate * kMaxCoordinate),
       "m^2",
       "smaller uncovered patches are not worth a trip",
       {},
       COVSIM_NUMBER(supervisor.min_region_area)},
      {"supervisor.standoff",
       Kind::number,
       closed(0, kMaxLength),
       "m",
       "waypoints this far short of the uncovered point, facing it (0: at the point, as "
       "the paper); with controller: isotropic at most half the disk's radius, "
       "sensing.range sqrt(sensing.half_angle / pi) / 2",
       {},
       COVSIM_NUMBER(supervisor.standoff)},
      {"supervisor.edge_clearance",
       Kind::number,
       closed(0, kMaxLength),
       "m",
       "waypoints at least this far inside D",
       {},
       COVSIM_NUMBER(supervisor.edge_clearance)},
      {"supervisor.send_idle_robots",
       Kind::boolean,
       kNone,
       "",
       "also send a robot alone once its footprint has met no uncovered cell for a window "
       "(false: only the paper's test on E)",
       {},
       COVSIM_BOOL(supervisor.send_idle_robots)},
      {"limits.u_max",
       Kind::optional_number,
       speed,
       "m/s",
       "clip |u| (absent: no limit)",
       {},
       COVSIM_OPTIONAL(limits.u_max),
       "none"},
      {"limits.omega_max",
       Kind::optional_number,
       speed,
       "rad/s",
       "clip |omega| (absent: no limit)",
       {},
       COVSIM_OPTIONAL(limits.omega_max),
       "none"},
      // ---- robots and obstacles ----
      // robots.profile comes before the keys that override its fields: plain keys are read
      // in this order.
      {"robots.profile", Kind::choice, kNone, "",
       "the platform (assets/README.md): ideal is the paper's instant unicycle; the others are "
       "differential drives whose wheel speeds and accelerations limit (u, omega). Its fields "
       "are the defaults of the robots.* keys below",
       profile_names(),
       [](const Scene& s) {
         Value v;
         const auto& all = builtin_profiles();
         for (std::size_t i = 0; i < all.size(); ++i)
           if (all[i].name == s.profile.name) v.choice = i;
         return v;
       },
       [](Scene& s, const Value& v) { s.profile = builtin_profiles().at(v.choice); }},
      {"robots.body_radius",
       Kind::number,
       length,
       "m",
       "the body's radius about its axis; at least track_width / 2",
       {},
       COVSIM_NUMBER(profile.body_radius),
       "the profile's"},
      {"robots.heading_jitter",
       Kind::number,
       closed(0.0, 0.1),
       "rad",
       "largest seeded turn of a robot whose initial heading lies on a grid mirror axis "
       "(a multiple of pi/4); 0 keeps the poses exact",
       {},
       COVSIM_NUMBER(heading_jitter)},
      {"robots.rear_rays",
       Kind::integer,
       closed(2, 1024),
       "",
       "rays of the rear proximity fan",
       {},
       COVSIM_INTEGER(rear_rays)},
      {"robots.mesh",
       Kind::mesh,
       kNone,
       "",
       "chassis mesh, relative to the scene file or in the asset path",
       {},
       COVSIM_TEXT(robot_mesh),
       "robot.obj"},
      {"robots.mass",
       Kind::number,
       open_closed(0, 1e6),
       "kg",
       "mass of a robot (Bullet world)",
       {},
       COVSIM_NUMBER(profile.mass),
       "the profile's"},
      {"robots.wheel_radius",
       Kind::optional_number,
       open_closed(0, 10),
       "m",
       "drive wheel radius (not for the ideal profile)",
       {},
       COVSIM_DRIVE(wheel_radius),
       "the profile's"},
      {"robots.track_width",
       Kind::optional_number,
       open_closed(0, 100),
       "m",
       "distance between the drive wheels' contact lines (not for the ideal profile)",
       {},
       COVSIM_DRIVE(track_width),
       "the profile's"},
      {"robots.wheel_separation_multiplier",
       Kind::optional_number,
       closed(1, 5),
       "",
       "skid steer: the wheel speeds of a turn use track_width x this, as ros2_control's "
       "diff_drive_controller does; 1 for a drive that turns on its wheels' contact lines (not "
       "for the ideal profile)",
       {},
       COVSIM_DRIVE(wheel_separation_multiplier),
       "the profile's"},
      {"robots.max_wheel_speed",
       Kind::optional_number,
       open_closed(0, 1e4),
       "rad/s",
       "top speed of either wheel; wheel_radius x this is the top speed, at most 1e4 m/s (not "
       "for the ideal profile)",
       {},
       COVSIM_DRIVE(max_wheel_speed),
       "the profile's"},
      {"robots.max_linear_velocity",
       Kind::optional_number,
       speed,
       "m/s",
       "top abs(u), the maker's velocity limit; u and omega are scaled together to meet it, the "
       "wheel speeds and max_angular_velocity (not for the ideal profile)",
       {},
       COVSIM_DRIVE(max_linear_velocity),
       "the profile's"},
      {"robots.max_angular_velocity",
       Kind::optional_number,
       open_closed(0, 100),
       "rad/s",
       "top abs(omega), the maker's velocity limit; u and omega are scaled together to meet it, "
       "the wheel speeds and max_linear_velocity (not for the ideal profile)",
       {},
       COVSIM_DRIVE(max_angular_velocity),
       "the profile's"},
      {"robots.max_linear_acceleration",
       Kind::optional_number,
       open_closed(0, 1e3),
       "m/s^2",
       "largest rise of abs(u) a second (speeding up), at most traction x 9.81 m/s^2 (not for "
       "the ideal profile)",
       {},
       COVSIM_DRIVE(max_linear_acceleration),
       "the profile's"},
      {"robots.max_linear_deceleration",
       Kind::optional_number,
       open_closed(0, 1e3),
       "m/s^2",
       "largest fall of abs(u) a second (braking), at most traction x 9.81 m/s^2 (not for the "
       "ideal profile)",
       {},
       COVSIM_DRIVE(max_linear_deceleration),
       "the profile's"},
      {"robots.max_angular_acceleration",
       Kind::optional_number,
       open_closed(0, 1e4),
       "rad/s^2",
       "largest change of omega a second; its wheels' contact lines (track_width / 2 from the "
       "axis) at most traction x 9.81 m/s^2 (not for the ideal profile)",
       {},
       COVSIM_DRIVE(max_angular_acceleration),
       "the profile's"},
      {"robots.traction",
       Kind::optional_number,
       open_closed(0, 2),
       "",
       "tyre-floor friction coefficient mu: max_linear_acceleration, max_linear_deceleration "
       "and max_angular_acceleration x track_width / 2 at most mu x 9.81 m/s^2; the Bullet "
       "world's grip across the heading (not for the ideal profile)",
       {},
       COVSIM_DRIVE(traction),
       "the profile's"},
      {"robots.friction",
       Kind::number,
       closed(0, 100),
       "",
       "friction coefficient of the body's contacts with robots, obstacles and walls (Bullet "
       "world); the tyres' grip on the floor is robots.traction",
       {},
       COVSIM_NUMBER(robot_friction)},
      {"robots.poses",
       Kind::poses,
       closed(-4 * kPi, 4 * kPi),
       "m, m, rad",
       "initial poses [x, y, theta]; or robots.placement",
       {},
       nullptr,
       nullptr,
       nullptr,
       "[[5, 5, 0]]"},
      {"robots.placement.count",
       Kind::placement,
       closed(1, static_cast<double>(kMaxRobots)),
       "",
       "number of robots placed at random from the seed (instead of poses)",
       {},
       nullptr,
       nullptr,
       "required"},
      {"robots.placement.clearance",
       Kind::placement,
       closed(0, kMaxLength),
       "m",
       "least distance between placed robots and from obstacle surfaces",
       {},
       nullptr,
       nullptr,
       "3.5"},
      {"robots.placement.margin",
       Kind::placement,
       closed(0, kMaxLength),
       "m",
       "least distance from D's edges",
       {},
       nullptr,
       nullptr,
       "1"},
      {"obstacles",
       Kind::obstacles,
       kNone,
       "",
       "cylinders standing on the ground (each must reach into D)",
       {},
       nullptr,
       nullptr,
       "none",
       "[]"},
      {"obstacles.*.centre",
       Kind::point,
       closed(-kMaxCoordinate, kMaxCoordinate),
       "m",
       "centre [x, y]",
       {},
       nullptr,
       nullptr,
       "required"},
      {"obstacles.*.radius", Kind::number, length, "m", "radius", {}, nullptr, nullptr, "required"},
      {"obstacles.*.height",
       Kind::number,
       closed(0.05, kMaxLength),
       "m",
       "height (Bullet world and frames)",
       {},
       nullptr,
       nullptr,
       "1"},
      {"physics.substep_hz",
       Kind::number,
       open_closed(0, kInf),
       "Hz",
       "fixed physics substeps a second (at most 10000 a step)",
       {},
       COVSIM_NUMBER(physics.substep_hz)},
      {"physics.walls",
       Kind::boolean,
       kNone,
       "",
       "static walls on D's boundary: a real arena (Bullet world; the paper has none)",
       {},
       COVSIM_BOOL(physics.walls)},
      {"physics.wall_height",
       Kind::number,
       closed(0.05, kMaxLength),
       "m",
       "height of the walls",
       {},
       COVSIM_NUMBER(physics.wall_height)},
      // ---- outputs ----
      {"outputs.record_every",
       Kind::number,
       time,
       "s",
       "simulated time between rows of the CSV logs",
       {},
       COVSIM_NUMBER(outputs.record_every)},
      {"outputs.heatmap_times",
       Kind::times,
       closed(0, kMaxTime),
       "s",
       "times of heatmap_tNNNN.png (the final map is always written)",
       {},
       nullptr,
       nullptr,
       "none",
       "[]"},
      {"outputs.robot_heatmaps",
       Kind::boolean,
       kNone,
       "",
       "each robot's own map at the end",
       {},
       COVSIM_BOOL(outputs.robot_heatmaps)},
      {"outputs.plots",
       Kind::boolean,
       kNone,
       "",
       "gnuplot plots of E, distances and paths",
       {},
       COVSIM_BOOL(outputs.plots)},
      {"outputs.plot_formats",
       Kind::choice,
       kNone,
       "",
       "files of each plot: PNG, and SVG and/or PDF beside it (vector, for papers)",
       {"png", "png+svg", "png+pdf", "png+svg+pdf"},
       COVSIM_ENUM(outputs.plot_formats, PlotFormats)},
      {"outputs.pixels_per_metre",
       Kind::integer,
       closed(1, 10000),
       "",
       "heatmap scale (at most 1e8 pixels in all)",
       {},
       COVSIM_INTEGER(outputs.heatmap_pixels_per_metre)},
      {"render.enabled",
       Kind::boolean,
       kNone,
       "",
       "camera frames and videos",
       {},
       COVSIM_BOOL(render.enabled)},
      {"render.rate",
       Kind::number,
       open_closed(0, 1e4),
       "frames/s",
       "frames a simulated second (at most 1 / dt)",
       {},
       COVSIM_NUMBER(render.rate)},
      {"render.overview",
       Kind::boolean,
       kNone,
       "",
       "the top-down view with the coverage map",
       {},
       COVSIM_BOOL(render.overview)},
      {"render.robots",
       Kind::boolean,
       kNone,
       "",
       "every robot's forward camera",
       {},
       COVSIM_BOOL(render.robots)},
      {"render.png",
       Kind::boolean,
       kNone,
       "",
       "PNG sequences under frames/",
       {},
       COVSIM_BOOL(render.png)},
      {"render.video",
       Kind::boolean,
       kNone,
       "",
       "video/overview.mp4 and video/robots.mp4 (a mosaic)",
       {},
       COVSIM_BOOL(render.video)},
      {"render.depth",
       Kind::boolean,
       kNone,
       "",
       "16-bit depth PNGs (mm) under frames/robot_<i>_depth/",
       {},
       COVSIM_BOOL(render.depth)},
      {"render.tint_ground",
       Kind::boolean,
       kNone,
       "",
       "robot cameras see their own coverage map on the ground",
       {},
       COVSIM_BOOL(render.tint_ground)},
      {"render.codec",
       Kind::choice,
       kNone,
       "",
       "first choice of video codec: avc1 (H.264), mp4v or MJPG",
       {"avc1", "mp4v", "MJPG"},
       [](const Scene& s) {
         Value v;
         v.choice = s.render.codec == "avc1" ? 0 : s.render.codec == "mp4v" ? 1 : 2;
         return v;
       },
       [](Scene& s, const Value& v) {
         s.render.codec = v.choice == 0 ? "avc1" : v.choice == 1 ? "mp4v" : "MJPG";
       }},
      {"render.playback_speed",
       Kind::number,
       open_closed(0, 1e4),
       "",
       "simulated seconds one video second shows (10: ten times real time); the videos' "
       "frame rate is render.rate x this, at most 240",
       {},
       COVSIM_NUMBER(render.playback_speed)},
      {"render.samples",
       Kind::integer,
       closed(0, 16),
       "",
       "multisampling: samples per pixel (1: none), at most what the device offers; 0: 4 on a "
       "GPU, 1 on a software renderer (llvmpipe, where 4 cost 2.5x a frame)",
       {},
       COVSIM_INTEGER(render.samples)},
      {"render.camera.width",
       Kind::integer,
       pixels,
       "px",
       "robot camera width",
       {},
       COVSIM_INTEGER(render.camera.width)},
      {"render.camera.height",
       Kind::integer,
       pixels,
       "px",
       "robot camera height",
       {},
       COVSIM_INTEGER(render.camera.height)},
      {"render.camera.mount_x",
       Kind::number,
       closed(-100, 100),
       "m",
       "camera ahead of the robot's axis",
       {},
       COVSIM_NUMBER(render.camera.mount_x)},
      {"render.camera.mount_z",
       Kind::number,
       open_closed(0, 100),
       "m",
       "camera above the ground",
       {},
       COVSIM_NUMBER(render.camera.mount_z)},
      {"render.camera.pitch",
       Kind::number,
       open(-kPi / 2, kPi / 2),
       "rad",
       "camera pitch, positive looks down",
       {},
       COVSIM_NUMBER(render.camera.pitch)},
      {"render.overview_size.width",
       Kind::derived_number,
       pixels,
       "px",
       "overview width, whole pixels (the colour bar's panel is added beside it); given alone, "
       "the height follows D's aspect",
       {},
       [](const Scene& s) {
         Value v;
         v.number = s.render.overview_width;
         return v;
       },
       [](Scene& s, const Value& v) { s.render.overview_width = static_cast<int>(v.number); },
       "D's aspect, 800 px on D's longer side"},
      {"render.overview_size.height",
       Kind::derived_number,
       pixels,
       "px",
       "overview height, whole pixels; given alone, the width follows D's aspect",
       {},
       [](const Scene& s) {
         Value v;
         v.number = s.render.overview_height;
         return v;
       },
       [](Scene& s, const Value& v) { s.render.overview_height = static_cast<int>(v.number); },
       "D's aspect, 800 px on D's longer side"},
      {"render.obstacle_mesh",
       Kind::mesh,
       kNone,
       "",
       "unit cylinder for rendering obstacles",
       {},
       COVSIM_TEXT(render.obstacle_mesh),
       "cylinder.obj"},
  };
}

#undef COVSIM_NUMBER
#undef COVSIM_INTEGER
#undef COVSIM_BOOL
#undef COVSIM_OPTIONAL
#undef COVSIM_ENUM
#undef COVSIM_TEXT
#undef COVSIM_DRIVE

}  // namespace

const std::vector<Key>& keys() {
  static const std::vector<Key> table = make_keys();
  return table;
}

const Key& key(const std::string& path) {
  for (const Key& k : keys()) {
    if (k.path == path) return k;
  }
  throw std::logic_error("scene key table has no '" + path + "'");
}

std::vector<std::string> children(const std::string& prefix) {
  std::vector<std::string> out;
  const std::string head = prefix.empty() ? "" : prefix + ".";
  for (const Key& k : keys()) {
    if (k.path.compare(0, head.size(), head) != 0 || k.path.size() == head.size()) continue;
    const std::string rest = k.path.substr(head.size());
    const std::string name = rest.substr(0, rest.find('.'));
    if (name == "*") continue;
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
    if (name == rest && (k.kind == Kind::angle || k.kind == Kind::derived_angle))
      out.push_back(name + "_deg");
  }
  return out;
}

}  // namespace scene_table

const char* to_string(ControllerKind c) {
  switch (c) {
    case ControllerKind::paper:
      return "paper";
    case ControllerKind::isotropic:
      return "isotropic";
    case ControllerKind::lawnmower:
      return "lawnmower";
    case ControllerKind::voronoi:
      return "voronoi";
  }
  return "paper";
}

}  // namespace covsim
