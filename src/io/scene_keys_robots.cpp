// The keys of the bodies in the world: the robots (platform, drive, where they start), the
// obstacles and the physics.
#include <limits>

#include "covsim/io/scene_keys_sections.hpp"

namespace covsim::scene_table {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<const char*> profile_names() {
  std::vector<const char*> out;
  for (const RobotProfile& p : builtin_profiles()) out.push_back(p.name.c_str());
  return out;
}

}  // namespace

std::vector<Key> robots_keys() {
  return {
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
       kLength,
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
  };
}

std::vector<Key> robots_drive_keys() {
  return {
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
       kSpeed,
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
  };
}

std::vector<Key> robots_placement_keys() {
  return {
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
  };
}

std::vector<Key> obstacles_keys() {
  return {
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
      {"obstacles.*.radius",
       Kind::number,
       kLength,
       "m",
       "radius",
       {},
       nullptr,
       nullptr,
       "required"},
      {"obstacles.*.height",
       Kind::number,
       closed(0.05, kMaxLength),
       "m",
       "height (Bullet world and frames)",
       {},
       nullptr,
       nullptr,
       "1"},
  };
}

std::vector<Key> physics_keys() {
  return {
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
  };
}

}  // namespace covsim::scene_table
