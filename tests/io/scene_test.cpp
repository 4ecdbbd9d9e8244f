// Scene loading: values, defaults, placement, overrides, round trip, and one test per kind of
// bad input, each checking that the message names the origin, the field and the reason.
#include "covsim/io/scene.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "covsim/io/assets.hpp"
#include "covsim/io/scene_keys.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

const char* const kOrigin = "test.yaml";

// A complete, valid scene; tests replace one line to make it bad.
const std::string kGood = R"(name: good
seed: 3
mode: safe
world: kinematic
domain: {min: [0, 0], max: [25, 20]}
grid: {resolution: 0.05}
time: {dt: 0.01, duration: 500}
stop_when_covered: true
covered_threshold: 0.02
sensing: {range: 6, half_angle: 0.5}
coverage: {c_star: 0.7, k_u: 0.3, k_omega: 1.5, map: global}
avoidance: {r: 3, detection_radius: 5.5, beta: 0.25, k_i: 12, k_i_margin: 1.2}
safety: {margin: 0.1, gamma: 3.0}
supervisor: {enabled: false, stall_rate: 1e-4, window: 8, give_up_time: 20}
limits: {u_max: 2.0, omega_max: 5.0}
robots:
  body_radius: 0.3
  rear_rays: 8
  poses:
    - [2, 3, 0.5]
    - [10, 10, -1]
obstacles:
  - {centre: [11, 15], radius: 1, height: 2.0}
  - {centre: [15, 5], radius: 1.5}
outputs: {record_every: 0.5, heatmap_times: [1, 10], robot_heatmaps: false, plots: false, pixels_per_metre: 10}
)";

// The smallest valid scene: required fields only.
const std::string kMinimal = R"(domain: {min: [0, 0], max: [10, 10]}
grid: {resolution: 0.1}
time: {dt: 0.01, duration: 5}
robots:
  poses: [[2, 2, 0]]
)";

/// kGood with the first line that starts with `prefix` (after indentation) replaced.
std::string with_line(const std::string& base, const std::string& prefix, const std::string& line) {
  std::string out;
  std::size_t pos = 0;
  bool done = false;
  while (pos < base.size()) {
    const std::size_t end = base.find('\n', pos);
    std::string l = base.substr(pos, end - pos);
    const std::size_t ind = l.find_first_not_of(' ');
    if (!done && ind != std::string::npos && l.compare(ind, prefix.size(), prefix) == 0) {
      l = l.substr(0, ind) + line;
      done = true;
    }
    out += l + "\n";
    pos = end == std::string::npos ? base.size() : end + 1;
  }
  EXPECT_TRUE(done) << "no line starts with " << prefix;
  return out;
}

/// The SceneError message of loading `yaml`, or "" when it loads.
std::string error_of(const std::string& yaml, const std::vector<Override>& ov = {}) {
  try {
    load_scene_text(yaml, kOrigin, ov);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

::testing::AssertionResult Mentions(const std::string& msg,
                                    std::initializer_list<const char*> parts) {
  if (msg.empty()) return ::testing::AssertionFailure() << "no error was raised";
  for (const char* p : parts)
    if (msg.find(p) == std::string::npos)
      return ::testing::AssertionFailure() << "message '" << msg << "' lacks '" << p << "'";
  return ::testing::AssertionSuccess();
}

void expect_equal(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.world, b.world);
  EXPECT_EQ(a.domain.xmin, b.domain.xmin);
  EXPECT_EQ(a.domain.ymin, b.domain.ymin);
  EXPECT_EQ(a.domain.xmax, b.domain.xmax);
  EXPECT_EQ(a.domain.ymax, b.domain.ymax);
  EXPECT_EQ(a.grid_resolution, b.grid_resolution);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.stop_when_covered, b.stop_when_covered);
  EXPECT_EQ(a.covered_threshold, b.covered_threshold);
  EXPECT_EQ(a.sensing.R, b.sensing.R);
  EXPECT_EQ(a.sensing.alpha, b.sensing.alpha);
  EXPECT_EQ(a.coverage.c_star, b.coverage.c_star);
  EXPECT_EQ(a.coverage.k_u, b.coverage.k_u);
  EXPECT_EQ(a.coverage.k_omega, b.coverage.k_omega);
  EXPECT_EQ(a.law_map, b.law_map);
  EXPECT_EQ(a.avoidance.r, b.avoidance.r);
  EXPECT_EQ(a.avoidance.R_d, b.avoidance.R_d);
  EXPECT_EQ(a.avoidance.alpha, b.avoidance.alpha);
  EXPECT_EQ(a.avoidance.beta, b.avoidance.beta);
  EXPECT_EQ(a.avoidance.k_i, b.avoidance.k_i);
  EXPECT_EQ(a.k_i_rule, b.k_i_rule);
  EXPECT_EQ(a.k_i_margin, b.k_i_margin);
  EXPECT_EQ(a.safety.r, b.safety.r);
  EXPECT_EQ(a.safety.margin, b.safety.margin);
  EXPECT_EQ(a.safety.gamma, b.safety.gamma);
  const SupervisorParams &p = a.supervisor, &q = b.supervisor;
  EXPECT_EQ(p.enabled, q.enabled);
  EXPECT_EQ(p.stall_rate, q.stall_rate);
  EXPECT_EQ(p.window, q.window);
  EXPECT_EQ(p.obstacle_clearance, q.obstacle_clearance);
  EXPECT_EQ(p.waypoint_separation, q.waypoint_separation);
  EXPECT_EQ(p.arrive_tolerance, q.arrive_tolerance);
  EXPECT_EQ(p.cruise_speed, q.cruise_speed);
  EXPECT_EQ(p.heading_gain, q.heading_gain);
  EXPECT_EQ(p.turn_rate, q.turn_rate);
  EXPECT_EQ(p.give_up_progress, q.give_up_progress);
  EXPECT_EQ(p.give_up_time, q.give_up_time);
  EXPECT_EQ(a.limits.u_max, b.limits.u_max);
  EXPECT_EQ(a.limits.omega_max, b.limits.omega_max);
  EXPECT_EQ(a.profile.name, b.profile.name);
  EXPECT_EQ(a.profile.ideal, b.profile.ideal);
  EXPECT_EQ(a.profile.wheel_radius, b.profile.wheel_radius);
  EXPECT_EQ(a.profile.track_width, b.profile.track_width);
  EXPECT_EQ(a.profile.wheel_separation_multiplier, b.profile.wheel_separation_multiplier);
  EXPECT_EQ(a.profile.max_wheel_speed, b.profile.max_wheel_speed);
  EXPECT_EQ(a.profile.max_linear_velocity, b.profile.max_linear_velocity);
  EXPECT_EQ(a.profile.max_angular_velocity, b.profile.max_angular_velocity);
  EXPECT_EQ(a.profile.max_linear_acceleration, b.profile.max_linear_acceleration);
  EXPECT_EQ(a.profile.max_linear_deceleration, b.profile.max_linear_deceleration);
  EXPECT_EQ(a.profile.max_angular_acceleration, b.profile.max_angular_acceleration);
  EXPECT_EQ(a.profile.traction, b.profile.traction);
  EXPECT_EQ(a.profile.mass, b.profile.mass);
  EXPECT_EQ(a.profile.body_radius, b.profile.body_radius);
  EXPECT_EQ(a.rear_rays, b.rear_rays);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].x, b.robots[i].x) << i;
    EXPECT_EQ(a.robots[i].y, b.robots[i].y) << i;
    EXPECT_EQ(a.robots[i].theta, b.robots[i].theta) << i;
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].centre, b.obstacles[i].centre) << i;
    EXPECT_EQ(a.obstacles[i].radius, b.obstacles[i].radius) << i;
    EXPECT_EQ(a.obstacles[i].height, b.obstacles[i].height) << i;
  }
  EXPECT_EQ(a.outputs.record_every, b.outputs.record_every);
  EXPECT_EQ(a.outputs.heatmap_times, b.outputs.heatmap_times);
  EXPECT_EQ(a.outputs.robot_heatmaps, b.outputs.robot_heatmaps);
  EXPECT_EQ(a.outputs.plots, b.outputs.plots);
  EXPECT_EQ(a.outputs.heatmap_pixels_per_metre, b.outputs.heatmap_pixels_per_metre);
}

// ---- good input -------------------------------------------------------------------------

TEST(SceneLoad, GoodSceneHasItsValues) {
  const Scene s = load_scene_text(kGood, kOrigin);
  EXPECT_EQ(s.name, "good");
  EXPECT_EQ(s.source_path, kOrigin);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.mode, ControlMode::safe);
  EXPECT_EQ(s.domain.xmax, 25.0);
  EXPECT_EQ(s.domain.ymax, 20.0);
  EXPECT_EQ(s.grid_resolution, 0.05);
  EXPECT_EQ(s.dt, 0.01);
  EXPECT_EQ(s.duration, 500.0);
  EXPECT_TRUE(s.stop_when_covered);
  EXPECT_EQ(s.covered_threshold, 0.02);
  EXPECT_EQ(s.sensing.R, 6.0);
  EXPECT_EQ(s.sensing.alpha, 0.5);
  EXPECT_EQ(s.coverage.k_omega, 1.5);
  EXPECT_EQ(s.law_map, LawMap::global);
  EXPECT_EQ(s.avoidance.r, 3.0);
  EXPECT_EQ(s.avoidance.R_d, 5.5);
  EXPECT_EQ(s.avoidance.alpha, 0.5);  // the sensing half-angle
  EXPECT_EQ(s.avoidance.beta, 0.25);
  EXPECT_EQ(s.avoidance.k_i, 12.0);
  EXPECT_EQ(s.k_i_margin, 1.2);
  EXPECT_EQ(s.safety.r, 3.0);  // the avoidance radius
  EXPECT_EQ(s.safety.margin, 0.1);
  EXPECT_EQ(s.safety.gamma, 3.0);
  EXPECT_FALSE(s.supervisor.enabled);
  EXPECT_EQ(s.supervisor.stall_rate, 1e-4);
  EXPECT_EQ(s.supervisor.window, 8.0);
  EXPECT_EQ(s.supervisor.give_up_time, 20.0);
  EXPECT_EQ(s.supervisor.turn_rate, SupervisorParams{}.turn_rate);
  EXPECT_EQ(s.limits.u_max, 2.0);
  EXPECT_EQ(s.limits.omega_max, 5.0);
  EXPECT_EQ(s.profile.body_radius, 0.3);
  EXPECT_EQ(s.rear_rays, 8);
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[1].x, 10.0);
  EXPECT_EQ(s.robots[1].theta, -1.0);
  EXPECT_FALSE(s.placement.has_value());
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].centre, Eigen::Vector2d(11, 15));
  EXPECT_EQ(s.obstacles[0].height, 2.0);
  EXPECT_EQ(s.obstacles[1].radius, 1.5);
  EXPECT_EQ(s.obstacles[1].height, 1.0);
  EXPECT_EQ(s.outputs.record_every, 0.5);
  EXPECT_EQ(s.outputs.heatmap_times, (std::vector<double>{1, 10}));
  EXPECT_FALSE(s.outputs.robot_heatmaps);
  EXPECT_FALSE(s.outputs.plots);
  EXPECT_EQ(s.outputs.heatmap_pixels_per_metre, 10);
}

TEST(SceneLoad, DefaultsFillEverythingOptional) {
  const Scene s = load_scene_text(kMinimal, "dir/minimal.yaml");
  EXPECT_EQ(s.name, "minimal");  // the file stem
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.mode, ControlMode::paper);
  EXPECT_EQ(s.world, WorldKind::bullet);
  EXPECT_EQ(s.physics.substep_hz, 240.0);
  EXPECT_TRUE(s.physics.walls);
  const RobotProfile& jackal = *find_profile("jackal");
  EXPECT_EQ(s.profile.name, "jackal");  // the default platform
  EXPECT_FALSE(s.profile.ideal);
  EXPECT_EQ(s.profile.mass, jackal.mass);
  EXPECT_EQ(s.profile.wheel_radius, jackal.wheel_radius);
  EXPECT_EQ(s.profile.track_width, jackal.track_width);
  EXPECT_EQ(s.profile.wheel_separation_multiplier, jackal.wheel_separation_multiplier);
  EXPECT_EQ(s.profile.max_wheel_speed, jackal.max_wheel_speed);
  EXPECT_EQ(s.profile.max_linear_velocity, jackal.max_linear_velocity);
  EXPECT_EQ(s.profile.max_angular_velocity, jackal.max_angular_velocity);
  EXPECT_EQ(s.profile.max_linear_acceleration, jackal.max_linear_acceleration);
  EXPECT_EQ(s.profile.max_linear_deceleration, jackal.max_linear_deceleration);
  EXPECT_EQ(s.profile.max_angular_acceleration, jackal.max_angular_acceleration);
  EXPECT_EQ(s.profile.traction, jackal.traction);
  EXPECT_EQ(s.robot_friction, 0.5);
  EXPECT_EQ(std::filesystem::path(s.robot_mesh), *find_asset("robot.obj"));
  EXPECT_FALSE(s.stop_when_covered);
  EXPECT_EQ(s.covered_threshold, 0.01);
  EXPECT_EQ(s.sensing.R, 6.0);
  EXPECT_DOUBLE_EQ(s.sensing.alpha, kPi / 6);
  EXPECT_EQ(s.coverage.c_star, 0.7);
  EXPECT_EQ(s.coverage.k_u, 0.3);
  EXPECT_EQ(s.coverage.k_omega, 1.0);
  EXPECT_EQ(s.law_map, LawMap::own);
  EXPECT_EQ(s.avoidance.r, 3.0);
  EXPECT_EQ(s.avoidance.R_d, 6.0);  // = sensing range
  EXPECT_EQ(s.avoidance.beta, s.sensing.alpha / 2);
  EXPECT_EQ(s.k_i_margin, 1.1);
  EXPECT_EQ(s.k_i_rule, KiRule::paper);
  EXPECT_DOUBLE_EQ(s.avoidance.k_i, 1.1 * backing_speed_bound(0.3, kPi / 6, 0.7, 6.0));
  EXPECT_DOUBLE_EQ(s.avoidance.k_i,
                   1.1 * 3 * 0.3 * (kPi / 6) * (0.7 * 6) * (0.7 * 6) / std::cos(kPi / 6));
  EXPECT_EQ(s.safety.r, 3.0);
  EXPECT_EQ(s.safety.margin, 0.05);
  EXPECT_EQ(s.safety.gamma, 2.0);
  EXPECT_TRUE(s.supervisor.enabled);
  EXPECT_EQ(s.supervisor.stall_rate, 2e-4);
  EXPECT_EQ(s.supervisor.give_up_time, 15.0);
  EXPECT_FALSE(s.limits.u_max.has_value());
  EXPECT_FALSE(s.limits.omega_max.has_value());
  EXPECT_EQ(s.profile.body_radius, jackal.body_radius);
  EXPECT_EQ(s.rear_rays, 16);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.outputs.record_every, 0.1);
  EXPECT_TRUE(s.outputs.heatmap_times.empty());
  EXPECT_TRUE(s.outputs.robot_heatmaps);
  EXPECT_TRUE(s.outputs.plots);
  EXPECT_EQ(s.outputs.heatmap_pixels_per_metre, 20);
}

TEST(SceneLoad, AnglesInDegrees) {
  const Scene s = load_scene_text(
      kMinimal + "sensing: {half_angle_deg: 40}\navoidance: {beta_deg: 10}\n", kOrigin);
  EXPECT_DOUBLE_EQ(s.sensing.alpha, 40 * kPi / 180);
  EXPECT_DOUBLE_EQ(s.avoidance.beta, 10 * kPi / 180);
  EXPECT_DOUBLE_EQ(s.avoidance.alpha, 40 * kPi / 180);
}

TEST(SceneLoad, PaperKiFollowsTheGains) {
  const Scene s =
      load_scene_text(kMinimal +
                          "sensing: {range: 5}\ncoverage: {k_u: 0.5, c_star: 1}\navoidance: {k_i: "
                          "paper, k_i_margin: 2, detection_radius: 5}\n",
                      kOrigin);
  EXPECT_EQ(s.k_i_rule, KiRule::paper);
  EXPECT_DOUBLE_EQ(s.avoidance.k_i, 2 * backing_speed_bound(0.5, kPi / 6, 1.0, 5.0));
}

TEST(SceneLoad, TightKiFollowsTheGains) {
  const Scene s = load_scene_text(kMinimal + "avoidance: {k_i: tight}\n", kOrigin);
  EXPECT_EQ(s.k_i_rule, KiRule::tight);
  EXPECT_DOUBLE_EQ(s.avoidance.k_i, 1.1 * tight_backing_speed_bound(s.sensing, 0.3, 0.7));
  // About a tenth of the paper's: 1.1 x 3.38 k_u against 1.1 x 32 k_u.
  EXPECT_NEAR(s.avoidance.k_i, 1.1 * 3.38 * 0.3, 0.01);
  const Scene n = load_scene_text(kMinimal + "avoidance: {k_i: 4.5}\n", kOrigin);
  EXPECT_EQ(n.k_i_rule, KiRule::number);
  EXPECT_EQ(n.avoidance.k_i, 4.5);
}

TEST(SceneLoad, ProfileByNameWithOverrides) {
  const Scene h =
      load_scene_text(with_line(kMinimal, "robots:", "robots:\n  profile: husky"), kOrigin);
  const RobotProfile& husky = *find_profile("husky");
  EXPECT_EQ(h.profile.name, "husky");
  EXPECT_EQ(h.profile.track_width, husky.track_width);
  EXPECT_EQ(h.profile.body_radius, husky.body_radius);
  EXPECT_EQ(h.profile.mass, husky.mass);
  const Scene t = load_scene_text(
      kMinimal, kOrigin,
      {parse_override("robots.profile=turtlebot3_burger"),
       parse_override("robots.wheel_radius=0.04"), parse_override("robots.track_width=0.2"),
       parse_override("robots.max_wheel_speed=5"),
       parse_override("robots.wheel_separation_multiplier=1.2"),
       parse_override("robots.max_linear_velocity=0.18"),
       parse_override("robots.max_angular_velocity=2.5"),
       parse_override("robots.max_linear_acceleration=1.5"),
       parse_override("robots.max_linear_deceleration=3"),
       parse_override("robots.max_angular_acceleration=2.5"), parse_override("robots.traction=0.6"),
       parse_override("robots.body_radius=0.15"), parse_override("robots.mass=1.5")});
  EXPECT_EQ(t.profile.name, "turtlebot3_burger");
  EXPECT_EQ(t.profile.wheel_radius, 0.04);
  EXPECT_EQ(t.profile.track_width, 0.2);
  EXPECT_EQ(t.profile.max_wheel_speed, 5.0);
  EXPECT_EQ(t.profile.wheel_separation_multiplier, 1.2);
  EXPECT_EQ(t.profile.max_linear_velocity, 0.18);
  EXPECT_EQ(t.profile.max_angular_velocity, 2.5);
  EXPECT_EQ(t.profile.max_linear_acceleration, 1.5);
  EXPECT_EQ(t.profile.max_linear_deceleration, 3.0);
  EXPECT_EQ(t.profile.max_angular_acceleration, 2.5);
  EXPECT_EQ(t.profile.traction, 0.6);
  EXPECT_EQ(t.profile.body_radius, 0.15);
  EXPECT_EQ(t.profile.mass, 1.5);
  const Scene i = load_scene_text(
      kMinimal, kOrigin,
      {parse_override("robots.profile=ideal"), parse_override("robots.body_radius=0.5")});
  EXPECT_TRUE(i.profile.ideal);
  EXPECT_EQ(i.profile.body_radius, 0.5);
  EXPECT_EQ(i.profile.mass, find_profile("ideal")->mass);
}

TEST(SceneLoad, IsotropicControllerTakesTheDiskAndAShortStandoff) {
  const Scene paper = load_scene_text(kMinimal, kOrigin);
  EXPECT_EQ(paper.sensing.shape, FootprintShape::cone);
  EXPECT_EQ(paper.supervisor.standoff, 3.0);
  const Scene iso = load_scene_text(kMinimal + "controller: isotropic\n", kOrigin);
  EXPECT_EQ(iso.sensing.shape, FootprintShape::disk);
  // The default 3 m would leave the point it is sent to see outside its 2.45 m disk.
  EXPECT_DOUBLE_EQ(iso.supervisor.standoff, 0.5 * disk_radius(iso.sensing));
  const Scene shorter =
      load_scene_text(kMinimal + "controller: isotropic\nsupervisor: {standoff: 0.4}\n", kOrigin);
  EXPECT_EQ(shorter.supervisor.standoff, 0.4);
  // The resolved scene reads back to the same.
  const Scene again = load_scene_text(scene_to_yaml(iso), kOrigin);
  EXPECT_EQ(again.sensing.shape, FootprintShape::disk);
  EXPECT_EQ(again.supervisor.standoff, iso.supervisor.standoff);
}

TEST(SceneLoad, ChatterGuardsDefaultOnWhereTheStrategyActsUnderTheLayer) {
  auto guards = [](const std::string& extra) {
    const Scene s = load_scene_text(kMinimal + extra, kOrigin);
    return std::make_pair(s.avoidance.hysteresis, s.avoidance.wedge_hold);
  };
  // The barrier alone guards the paper's controller in safe mode: nothing to act on.
  EXPECT_EQ(guards("mode: safe\n"), std::make_pair(0.0, 0.0));
  EXPECT_EQ(guards("controller: lawnmower\n"), std::make_pair(0.0, 0.0));  // paper mode
  EXPECT_EQ(guards("mode: safe\ncontroller: lawnmower\n"), std::make_pair(0.5, 3.0));
  EXPECT_EQ(guards("mode: safe\navoidance: {safe_guard: strategy}\n"), std::make_pair(0.5, 3.0));
  // A value given is kept, 0 included.
  EXPECT_EQ(
      guards("mode: safe\ncontroller: lawnmower\navoidance: {hysteresis: 0, wedge_hold: 1}\n"),
      std::make_pair(0.0, 1.0));
  // The resolved scene reads back to the same.
  const Scene s = load_scene_text(kMinimal + "mode: safe\ncontroller: lawnmower\n", kOrigin);
  const Scene again = load_scene_text(scene_to_yaml(s), kOrigin);
  EXPECT_EQ(again.avoidance.hysteresis, 0.5);
  EXPECT_EQ(again.avoidance.wedge_hold, 3.0);
}

// ---- bad input: one test per case -------------------------------------------------------

TEST(SceneError, IsotropicControllerWithOcclusion) {
  EXPECT_TRUE(Mentions(error_of(kMinimal + "controller: isotropic\nsensing: {occlusion: true}\n"),
                       {kOrigin, "sensing.occlusion", "controller: isotropic", "disk"}));
  EXPECT_TRUE(Mentions(
      error_of(kMinimal + "sensing: {occlusion: true}\n", {parse_override("controller=isotropic")}),
      {kOrigin, "sensing.occlusion", "controller: isotropic"}));
}

TEST(SceneError, UnknownTopLevelKey) {
  EXPECT_TRUE(Mentions(error_of(kGood + "sensnig: {range: 5}\n"),
                       {"test.yaml:26:", "sensnig", "unknown key"}));
}

TEST(SceneError, UnknownNestedKey) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "sensing:", "sensing: {range: 6, half_angel: 0.5}")),
               {"test.yaml:10:", "sensing.half_angel", "unknown key", "half_angle_deg"}));
}

TEST(SceneError, UnknownKeyInListEntry) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "- {centre: [15, 5]",
                                          "- {centre: [15, 5], radius: 1, colour: red}")),
                       {"test.yaml:24:", "obstacles.1.colour", "unknown key"}));
}

TEST(SceneError, DuplicateKey) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "sensing:", "sensing: {range: 6, range: 7}")),
                       {"test.yaml:10:", "sensing.range", "duplicate key"}));
}

TEST(SceneError, MissingRequiredSection) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "time:", "")),
                       {"test.yaml", "time", "missing required field"}));
}

TEST(SceneError, MissingRequiredField) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "time:", "time: {dt: 0.01}")),
                       {"test.yaml:7:", "time.duration", "missing required field"}));
}

TEST(SceneError, MissingPosesAndPlacement) {
  EXPECT_TRUE(Mentions(
      error_of(kMinimal.substr(0, kMinimal.find("robots:")) + "robots: {body_radius: 0.4}\n"),
      {"test.yaml:4:", "robots", "missing robots.poses or robots.placement"}));
}

TEST(SceneError, StringWhereNumber) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "sensing:", "sensing: {range: six, half_angle: 0.5}")),
               {"test.yaml:10:", "sensing.range", "expected a number", "six"}));
}

TEST(SceneError, QuotedNumberIsAString) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "sensing:", "sensing: {range: \"6\", half_angle: 0.5}")),
               {"test.yaml:10:", "sensing.range", "expected a number", "quoted string"}));
}

TEST(SceneError, MapWhereNumber) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "coverage:", "coverage: {c_star: {a: 1}}")),
                       {"test.yaml:11:", "coverage.c_star", "expected a number, got a map"}));
}

TEST(SceneError, NumberWhereBool) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "stop_when_covered:", "stop_when_covered: 3")),
                       {"test.yaml:8:", "stop_when_covered", "expected true or false"}));
}

TEST(SceneError, FractionWhereInteger) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "rear_rays:", "rear_rays: 8.5")),
                       {"test.yaml:18:", "robots.rear_rays", "expected an integer"}));
}

TEST(SceneError, NegativeSeed) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "seed:", "seed: -3")),
                       {"test.yaml:2:", "seed", "non-negative integer"}));
}

TEST(SceneError, BadEnum) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "mode:", "mode: careful")),
                       {"test.yaml:3:", "mode", "paper | safe", "careful"}));
}

TEST(SceneError, NaN) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "time:", "time: {dt: .nan, duration: 500}")),
                       {"test.yaml:7:", "time.dt", "finite"}));
}

TEST(SceneError, Infinity) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "time:", "time: {dt: 0.01, duration: .inf}")),
                       {"test.yaml:7:", "time.duration", "finite"}));
}

TEST(SceneError, NonPositiveRange) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "sensing:", "sensing: {range: 0, half_angle: 0.5}")),
               {"test.yaml:10:", "sensing.range", "must be > 0"}));
}

TEST(SceneError, HalfAngleTooWide) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "sensing:", "sensing: {range: 6, half_angle: 1.6}")),
               {"test.yaml:10:", "sensing.half_angle", "(0, pi/2)"}));
}

TEST(SceneError, HalfAngleNotPositive) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "sensing:", "sensing: {range: 6, half_angle: 0}")),
                       {"test.yaml:10:", "sensing.half_angle", "(0, pi/2)"}));
}

TEST(SceneError, HalfAngleDegreesTooWide) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "sensing:", "sensing: {range: 6, half_angle_deg: 90}")),
               {"test.yaml:10:", "sensing.half_angle_deg", "(0, 90) degrees"}));
}

TEST(SceneError, HalfAngleGivenTwice) {
  EXPECT_TRUE(Mentions(
      error_of(with_line(kGood, "sensing:", "sensing: {half_angle: 0.5, half_angle_deg: 30}")),
      {"test.yaml:10:", "sensing.half_angle_deg", "not both"}));
}

TEST(SceneError, BetaNotBelowAlpha) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "avoidance:", "avoidance: {r: 3, beta: 0.5}")),
               {"test.yaml:12:", "avoidance.beta", "must be in (0, sensing half-angle 0.5)"}));
}

TEST(SceneError, BetaNotPositive) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "avoidance:", "avoidance: {r: 3, beta_deg: -1}")),
                       {"test.yaml:12:", "avoidance.beta_deg", "degrees"}));
}

TEST(SceneError, DetectionRadiusNotAboveSafetyRadius) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "avoidance:", "avoidance: {r: 3, detection_radius: 3}")),
               {"test.yaml:12:", "avoidance.detection_radius", "must exceed avoidance.r"}));
}

TEST(SceneError, DefaultedDetectionRadiusNotAboveSafetyRadius) {
  EXPECT_TRUE(Mentions(error_of(kMinimal + "sensing: {range: 2}\n"),
                       {"test.yaml", "avoidance.detection_radius", "defaulted to sensing.range"}));
}

TEST(SceneError, UnknownCodecAndBadResolution) {
  EXPECT_TRUE(Mentions(error_of(kMinimal + "render: {codec: divx}\n"), {"render.codec", "avc1"}));
  EXPECT_TRUE(Mentions(error_of(kMinimal + "render: {camera: {width: 0}}\n"),
                       {"render.camera.width", "[16, 8192]"}));
}

TEST(SceneError, DurationNotAWholeNumberOfSteps) {
  EXPECT_TRUE(Mentions(error_of(with_line(kMinimal, "time:", "time: {dt: 0.3, duration: 0.5}")),
                       {"time.duration", "whole number of time.dt"}));
  EXPECT_TRUE(
      Mentions(error_of(with_line(kMinimal, "time:", "time: {dt: 1e-300, duration: 1e300}")),
               {"time.duration", "more than 1e9"}));
}

TEST(SceneError, FrameRateAboveOneFrameAStep) {
  EXPECT_TRUE(
      Mentions(error_of(kMinimal + "render: {rate: 1000}\n"), {"render.rate", "one frame a step"}));
}

TEST(SceneError, HeatmapsTooLarge) {
  EXPECT_TRUE(Mentions(error_of(kMinimal + "outputs: {pixels_per_metre: 2000}\n"),
                       {"outputs.pixels_per_metre", "more than 1e8"}));
}

TEST(SceneError, ObstacleTooLowForTheRearRays) {
  EXPECT_TRUE(
      Mentions(error_of(kMinimal + "obstacles: [{centre: [8, 8], radius: 1, height: 0.001}]\n"),
               {"obstacles.0.height", ">= 0.05"}));
  EXPECT_TRUE(Mentions(error_of(kMinimal + "physics: {substep_hz: 1e9}\n"),
                       {"physics.substep_hz", "10000 substeps"}));
}

TEST(SceneLoad, MeshPathsAreAbsolute) {
  const Scene s = load_scene_text(kMinimal, "minimal.yaml");
  EXPECT_TRUE(std::filesystem::path(s.robot_mesh).is_absolute());
  EXPECT_TRUE(std::filesystem::path(s.render.obstacle_mesh).is_absolute());
}

TEST(SceneError, UnknownWorld) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "world:", "world: ode")),
                       {"test.yaml:4:", "world", "bullet"}));
}

// Mesh paths are relative to the scene file; these name the test meshes from tests/scenes/.
std::string with_mesh(const std::string& mesh) {
  return with_line(kGood, "body_radius:", "body_radius: 0.3\n  mesh: " + mesh);
}
std::string mesh_error(const std::string& mesh) {
  try {
    load_scene_text(with_mesh(mesh), std::string(COVSIM_TEST_DIR) + "/scenes/mesh.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SceneError, MissingMesh) {
  EXPECT_TRUE(Mentions(mesh_error("../io/assets/nothing_here.obj"),
                       {"mesh.yaml:", "robots.mesh", "nothing_here.obj", "no such file",
                        "beside the scene file", "asset path", "COVSIM_ASSET_PATH"}));
}

TEST(SceneError, CorruptMesh) {
  EXPECT_TRUE(Mentions(mesh_error("../io/assets/corrupt.obj"),
                       {"robots.mesh", "corrupt.obj", "assimp cannot read it"}));
}

TEST(SceneError, MeshWithoutTriangles) {
  EXPECT_TRUE(
      Mentions(mesh_error("../io/assets/empty.obj"), {"robots.mesh", "empty.obj", "no triangles"}));
}

TEST(SceneError, NonPositiveMass) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "body_radius:", "body_radius: 0.3\n  mass: 0")),
                       {"test.yaml:", "robots.mass", "must be > 0"}));
}

TEST(SceneError, NonPositiveSubstepRate) {
  EXPECT_TRUE(Mentions(error_of(kMinimal + "physics: {substep_hz: -1}\n"),
                       {"physics.substep_hz", "must be > 0"}));
}

TEST(SceneError, NonPositiveCStar) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "coverage:", "coverage: {c_star: -0.7}")),
                       {"test.yaml:11:", "coverage.c_star", "must be > 0"}));
}

TEST(SceneError, NonPositiveKi) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "avoidance:", "avoidance: {k_i: 0}")),
                       {"test.yaml:12:", "avoidance.k_i", "must be > 0"}));
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "avoidance:", "avoidance: {k_i: fast}")),
                       {"test.yaml:12:", "avoidance.k_i", "a number, 'paper' or 'tight'", "fast"}));
}

TEST(SceneError, AutoKiWasRenamed) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "avoidance:", "avoidance: {k_i: auto}")),
                       {"test.yaml:12:", "avoidance.k_i", "'auto' is now called 'paper'"}));
}

// kGood's robots section with one more line after body_radius.
std::string with_robot_key(const std::string& line) {
  return with_line(kGood, "body_radius:", "body_radius: 0.3\n  " + line);
}

TEST(SceneError, UnknownProfile) {
  EXPECT_TRUE(Mentions(error_of(with_robot_key("profile: roomba")),
                       {"test.yaml:18:", "robots.profile", "ideal", "turtlebot3_burger", "jackal",
                        "husky", "roomba"}));
}

TEST(SceneError, DriveFieldsOutOfRange) {
  const std::pair<const char*, const char*> cases[] = {
      {"wheel_radius: 0", "must be > 0"},
      {"wheel_radius: -0.1", "must be > 0"},
      {"wheel_radius: .nan", "finite"},
      {"wheel_radius: 50", "must be at most 10 m"},
      {"track_width: 0", "must be > 0"},
      {"track_width: .inf", "finite"},
      {"track_width: 1e300", "must be at most"},
      {"max_wheel_speed: 0", "must be > 0"},
      {"max_wheel_speed: -20", "must be > 0"},
      {"max_wheel_speed: 1e9", "must be at most"},
      {"max_linear_acceleration: 0", "must be > 0"},
      {"max_linear_acceleration: 1e6", "must be at most"},
      {"max_angular_acceleration: -1", "must be > 0"},
      {"max_angular_acceleration: .nan", "finite"},
      {"max_angular_acceleration: 1e300", "must be at most"},
      // The fields the makers publish that covsim lacked: hostile values of each.
      {"wheel_separation_multiplier: -1.5", "must be >= 1"},
      {"wheel_separation_multiplier: 0", "must be >= 1"},
      {"wheel_separation_multiplier: 0.5", "must be >= 1"},
      {"wheel_separation_multiplier: .nan", "finite"},
      {"wheel_separation_multiplier: .inf", "finite"},
      {"wheel_separation_multiplier: 1e300", "must be at most 5"},
      {"max_linear_velocity: -2", "must be > 0"},
      {"max_linear_velocity: 0", "must be > 0"},
      {"max_linear_velocity: .nan", "finite"},
      {"max_linear_velocity: 1e300", "must be at most 10000 m/s"},
      {"max_angular_velocity: -4", "must be > 0"},
      {"max_angular_velocity: 0", "must be > 0"},
      {"max_angular_velocity: .nan", "finite"},
      {"max_angular_velocity: -.inf", "finite"},
      {"max_angular_velocity: 1e300", "must be at most 100 rad/s"},
      {"traction: -0.8", "must be > 0"},
      {"traction: 0", "must be > 0"},
      {"traction: .nan", "finite"},
      {"traction: 1e300", "must be at most 2"},
      {"max_linear_deceleration: -4", "must be > 0"},
      {"max_linear_deceleration: 0", "must be > 0"},
      {"max_linear_deceleration: .nan", "finite"},
      {"max_linear_deceleration: 1e300", "must be at most 1000 m/s^2"},
  };
  for (const auto& [line, reason] : cases) {
    const std::string field =
        std::string("robots.") + std::string(line).substr(0, std::string(line).find(':'));
    EXPECT_TRUE(Mentions(error_of(with_robot_key(line)), {"test.yaml:18:", field.c_str(), reason}))
        << line;
  }
  // Each in range, together too fast: wheel_radius x max_wheel_speed.
  EXPECT_TRUE(Mentions(error_of(with_robot_key("wheel_radius: 5\n  max_wheel_speed: 5000")),
                       {"test.yaml:19:", "robots.max_wheel_speed", "top speed", "m/s"}));
}

TEST(SceneError, DriveFieldOnTheIdealProfile) {
  for (const char* key :
       {"wheel_radius: 0.1", "track_width: 0.3", "wheel_separation_multiplier: 1.5",
        "max_wheel_speed: 10", "max_linear_velocity: 1", "max_angular_velocity: 2",
        "max_linear_acceleration: 2", "max_linear_deceleration: 4", "max_angular_acceleration: 3",
        "traction: 0.8"}) {
    const std::string field =
        std::string("robots.") + std::string(key).substr(0, std::string(key).find(':'));
    EXPECT_TRUE(Mentions(error_of(with_robot_key(std::string("profile: ideal\n  ") + key)),
                         {"test.yaml:19:", field.c_str(), "the ideal profile has no wheels",
                          "instant unicycle", "remove the key"}))
        << key;
  }
  // Body and mass are the ideal robot's too.
  EXPECT_EQ(error_of(with_robot_key("profile: ideal\n  mass: 3")), "");
}

// An acceleration above what the tyres transmit (traction x g) is refused, not clamped: the
// run's limit is the one its scene states. The message names the field, and points at the
// key that broke it.
TEST(SceneError, AccelerationAboveTheTyresTraction) {
  // The jackal's published ROS 1 acceleration, 20 m/s^2, against 0.8 x 9.81 = 7.848 m/s^2.
  EXPECT_TRUE(Mentions(error_of(with_robot_key("max_linear_acceleration: 20")),
                       {"test.yaml:18:", "robots.max_linear_acceleration", "20 m/s^2",
                        "more than the tyres can transmit", "0.8 x 9.81", "7.848 m/s^2"}));
  EXPECT_TRUE(Mentions(error_of(kGood, {parse_override("robots.max_linear_acceleration=1e3")}),
                       {"robots.max_linear_acceleration", "1000 m/s^2", "(set by an override)"}));
  EXPECT_TRUE(Mentions(error_of(with_robot_key("max_linear_deceleration: 9.81")),
                       {"test.yaml:18:", "robots.max_linear_deceleration", "9.81 m/s^2",
                        "more than the tyres can transmit", "7.848 m/s^2"}));
  // Exactly at the limit is allowed; just above it is not.
  EXPECT_EQ(error_of(with_robot_key("max_linear_acceleration: 7.848")), "");
  EXPECT_NE(error_of(with_robot_key("max_linear_acceleration: 7.849")), "");
  // Turning: 100 rad/s^2 moves the jackal's contact lines, 0.188 m out, at 18.78 m/s^2.
  EXPECT_TRUE(Mentions(error_of(with_robot_key("max_angular_acceleration: 100")),
                       {"test.yaml:18:", "robots.max_angular_acceleration", "100 rad/s^2",
                        "0.187795 m from the axis", "18.78 m/s^2", "7.848 m/s^2"}));
  // A floor too slippery for the profile's own limits: the traction key is named, and the
  // field it no longer carries.
  EXPECT_TRUE(Mentions(error_of(with_robot_key("traction: 0.1")),
                       {"test.yaml:18:", "robots.traction",
                        "robots.max_linear_acceleration 2 m/s^2", "0.981 m/s^2"}));
  EXPECT_TRUE(Mentions(error_of(with_robot_key("traction: 0.3")),
                       {"test.yaml:18:", "robots.traction",
                        "robots.max_linear_deceleration 4 m/s^2", "2.943 m/s^2"}));
  // A wider track turns the same angular acceleration into a faster rim: the track is named.
  EXPECT_TRUE(Mentions(
      error_of(with_line(kMinimal, "robots:", "robots:\n  body_radius: 2.5\n  track_width: 4.5")),
      {"test.yaml:6:", "robots.track_width", "robots.max_angular_acceleration 4 rad/s^2",
       "9 m/s^2"}));
  // Every shipped profile passes as it is.
  for (const RobotProfile& p : builtin_profiles())
    EXPECT_EQ(error_of(with_line(kGood, "body_radius:", "body_radius: 0.6\n  profile: " + p.name)),
              "")
        << p.name;
}

TEST(SceneError, BodyThatDoesNotHoldTheWheels) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "body_radius:", "body_radius: 0.05")),
                       {"test.yaml:17:", "robots.body_radius", "0.05 m does not fit the drive",
                        "the wheels are 0.187795 m from the axis (track_width / 2)"}));
  // Pointed at the key that broke it: the track, when the body is the profile's.
  EXPECT_TRUE(Mentions(error_of(with_line(kMinimal, "robots:", "robots:\n  track_width: 0.8")),
                       {"test.yaml:5:", "robots.track_width", "robots.body_radius 0.333 m",
                        "does not fit the drive", "0.4 m from the axis"}));
  EXPECT_TRUE(Mentions(error_of(with_robot_key("track_width: 0.8")),
                       {"test.yaml:17:", "robots.body_radius", "0.3 m does not fit the drive",
                        "0.4 m from the axis"}));
  // Exactly at the wheels is enough.
  EXPECT_EQ(error_of(with_robot_key("track_width: 0.6")), "");
}

TEST(SceneError, NonPositiveDt) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "time:", "time: {dt: 0, duration: 500}")),
                       {"test.yaml:7:", "time.dt", "must be > 0"}));
}

TEST(SceneError, DtAboveDuration) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "time:", "time: {dt: 2, duration: 1}")),
                       {"test.yaml:7:", "time.dt", "must not exceed time.duration"}));
}

TEST(SceneError, DomainMaxNotAboveMin) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "domain:", "domain: {min: [0, 0], max: [25, 0]}")),
                       {"test.yaml:5:", "domain.max", "must exceed domain.min"}));
}

TEST(SceneError, DomainCornerNotAPair) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "domain:", "domain: {min: [0, 0, 0], max: [25, 20]}")),
               {"test.yaml:5:", "domain.min", "expected [x, y]"}));
}

TEST(SceneError, GridNotAMultiple) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "grid:", "grid: {resolution: 0.07}")),
                       {"test.yaml:6:", "grid.resolution", "not a multiple of 0.07"}));
}

TEST(SceneError, CoveredThresholdOutOfRange) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "covered_threshold:", "covered_threshold: 1")),
                       {"test.yaml:9:", "covered_threshold", "(0, 1)"}));
}

TEST(SceneError, EmptyRobotList) {
  EXPECT_TRUE(Mentions(error_of(with_line(kMinimal, "poses:", "poses: []")),
                       {"test.yaml:5:", "robots.poses", "empty"}));
}

TEST(SceneError, ZeroPlacementCount) {
  EXPECT_TRUE(Mentions(error_of(with_line(kMinimal, "poses:", "placement: {count: 0}")),
                       {"test.yaml:5:", "robots.placement.count", "empty"}));
}

TEST(SceneError, PosesAndPlacementBoth) {
  EXPECT_TRUE(Mentions(error_of(kMinimal + "  placement: {count: 2}\n"),
                       {"test.yaml:6:", "robots.placement", "not both"}));
}

TEST(SceneError, PoseNotATriple) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "- [10, 10, -1]", "- [10, 10]")),
                       {"test.yaml:21:", "robots.poses.1", "expected [x, y, theta]"}));
}

TEST(SceneError, RobotsOverlap) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "- [10, 10, -1]", "- [2.5, 3, -1]")),
                       {"test.yaml:21:", "robots.poses.1", "overlaps robot 0", "2 * body_radius"}));
}

TEST(SceneError, RobotOverlapsObstacle) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "- [10, 10, -1]", "- [11, 13.8, -1]")),
               {"test.yaml:21:", "robots.poses.1", "overlaps obstacle 0", "radius + body_radius"}));
}

TEST(SceneError, RobotOutsideDomain) {
  EXPECT_TRUE(Mentions(
      error_of(with_line(kGood, "- [2, 3, 0.5]", "- [0.2, 3, 0.5]")),
      {"test.yaml:20:", "robots.poses.0", "not at least body_radius 0.3 inside the domain"}));
}

TEST(SceneError, NonPositiveObstacleRadius) {
  EXPECT_TRUE(
      Mentions(error_of(with_line(kGood, "- {centre: [15, 5]", "- {centre: [15, 5], radius: 0}")),
               {"test.yaml:24:", "obstacles.1.radius", "must be > 0"}));
}

TEST(SceneError, SyntaxError) {
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "grid:", "grid: {resolution: 0.05")),
                       {"test.yaml:", "YAML syntax error"}));
  // An unclosed flow map is reported where the parser gives up; a bad indent on its line.
  EXPECT_TRUE(Mentions(error_of("domain: {min: [0, 0], max: [1, 1]}\n  grid: 3\n"),
                       {"test.yaml:2:", "YAML syntax error"}));
}

TEST(SceneError, EmptyDocument) {
  EXPECT_TRUE(Mentions(error_of(""), {"test.yaml", "empty"}));
  EXPECT_TRUE(Mentions(error_of("- 1\n- 2\n"), {"test.yaml:1:", "expected a map"}));
}

TEST(SceneError, MissingFile) {
  const std::string path = COVSIM_TEST_DIR "/scenes/does_not_exist.yaml";
  try {
    load_scene(path);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_TRUE(Mentions(e.what(), {path.c_str(), "No such file or directory"}));
  }
}

TEST(SceneError, DirectoryIsNotAFile) {
  try {
    load_scene(COVSIM_TEST_DIR "/scenes");
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_TRUE(Mentions(e.what(), {COVSIM_TEST_DIR "/scenes", "Is a directory"}));
  }
}

TEST(SceneError, SyntaxErrorInFileNamesTheFile) {
  const auto path = std::filesystem::temp_directory_path() / "covsim_scene_test_bad.yaml";
  {
    std::ofstream out(path);
    out << "domain: {min: [0, 0], max: [1, 1]}\ngrid: [\n";
  }
  try {
    load_scene(path.string());
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_TRUE(Mentions(e.what(), {path.string().c_str(), "YAML syntax error"}));
  }
  std::filesystem::remove(path);
}

// ---- placement --------------------------------------------------------------------------

const std::string kPlaced = R"(seed: 5
domain: {min: [0, 0], max: [20, 20]}
grid: {resolution: 0.1}
time: {dt: 0.01, duration: 5}
robots:
  placement: {count: 8, clearance: 3.2, margin: 1.5}
obstacles:
  - {centre: [10, 10], radius: 2}
  - {centre: [4, 15], radius: 1}
)";

TEST(ScenePlacement, SameSeedSamePoses) {
  const Scene a = load_scene_text(kPlaced, kOrigin);
  const Scene b = load_scene_text(kPlaced, kOrigin);
  ASSERT_EQ(a.robots.size(), 8u);
  ASSERT_TRUE(a.placement.has_value());
  EXPECT_EQ(a.placement->count, 8);
  EXPECT_EQ(a.placement->clearance, 3.2);
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].x, b.robots[i].x);
    EXPECT_EQ(a.robots[i].y, b.robots[i].y);
    EXPECT_EQ(a.robots[i].theta, b.robots[i].theta);
  }
}

TEST(ScenePlacement, OtherSeedOtherPoses) {
  const Scene a = load_scene_text(kPlaced, kOrigin);
  const Scene b = load_scene_text(kPlaced, kOrigin, {parse_override("seed=6")});
  ASSERT_EQ(a.robots.size(), b.robots.size());
  int same = 0;
  for (std::size_t i = 0; i < a.robots.size(); ++i) same += a.robots[i].x == b.robots[i].x;
  EXPECT_EQ(same, 0);
}

TEST(ScenePlacement, RespectsClearancesMarginAndHeadingRange) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Scene s =
        load_scene_text(kPlaced, kOrigin, {parse_override("seed=" + std::to_string(seed))});
    ASSERT_EQ(s.robots.size(), 8u);
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const Pose& q = s.robots[i];
      EXPECT_GE(q.x, 1.5);
      EXPECT_LE(q.x, 18.5);
      EXPECT_GE(q.y, 1.5);
      EXPECT_LE(q.y, 18.5);
      EXPECT_GT(q.theta, -kPi);
      EXPECT_LE(q.theta, kPi);
      // The clearance always; the detection radius (sensing.range, 6) unless it warned.
      const double apart = s.warnings.empty() ? 6.0 : 3.2;
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GE((q.position() - s.robots[j].position()).norm(), apart);
      for (const Obstacle& o : s.obstacles)
        EXPECT_GE((q.position() - o.centre).norm() - o.radius, 3.2);
    }
  }
}

TEST(ScenePlacement, UncongestedWithoutWarnings) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Scene s = load_scene_text(kPlaced, kOrigin,
                                    {parse_override("seed=" + std::to_string(seed)),
                                     parse_override("robots.placement.count=4")});
    EXPECT_TRUE(s.warnings.empty()) << seed;
    for (std::size_t i = 0; i < s.robots.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GE((s.robots[i].position() - s.robots[j].position()).norm(), 6.0);
  }
  // A clearance above the detection radius rules.
  const Scene c = load_scene_text(
      kPlaced, kOrigin,
      {parse_override("avoidance.detection_radius=4"), parse_override("robots.placement.count=4"),
       parse_override("robots.placement.clearance=5.5")});
  EXPECT_TRUE(c.warnings.empty());
  for (std::size_t i = 0; i < c.robots.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE((c.robots[i].position() - c.robots[j].position()).norm(), 5.5);
}

TEST(ScenePlacement, CrowdedFallsBackToTheClearanceWithAWarning) {
  const std::vector<Override> ov = {parse_override("robots.placement.count=12")};
  const Scene a = load_scene_text(kPlaced, kOrigin, ov);
  const Scene b = load_scene_text(kPlaced, kOrigin, ov);
  ASSERT_EQ(a.robots.size(), 12u);
  ASSERT_EQ(a.warnings.size(), 1u);
  EXPECT_TRUE(
      Mentions(a.warnings[0], {"robots.placement", "12 robots", "6 m", "avoidance.detection_radius",
                               "at least 3.2 m apart", "closest two"}));
  EXPECT_EQ(a.warnings, b.warnings);
  double closest = 1e9;
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].x, b.robots[i].x);  // deterministic
    EXPECT_EQ(a.robots[i].y, b.robots[i].y);
    EXPECT_EQ(a.robots[i].theta, b.robots[i].theta);
    for (std::size_t j = 0; j < i; ++j) {
      const double d = (a.robots[i].position() - a.robots[j].position()).norm();
      EXPECT_GE(d, 3.2);
      closest = std::min(closest, d);
    }
  }
  EXPECT_LT(closest, 6.0);
  // The resolved file holds the poses: it reloads to the same robots, without the warning.
  const Scene r = load_scene_text(scene_to_yaml(a), kOrigin);
  expect_equal(a, r);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(ScenePlacement, ImpossiblePlacementFails) {
  EXPECT_TRUE(Mentions(error_of(kPlaced, {parse_override("robots.placement.count=40")}),
                       {"test.yaml:6:", "robots.placement", "could not place robot", "attempts"}));
  // More than discs of that size can ever pack: refused at once, without searching.
  EXPECT_TRUE(Mentions(error_of(kPlaced, {parse_override("robots.placement.count=60")}),
                       {"test.yaml:6:", "robots.placement", "60 robots", "cannot fit"}));
  // The margin is named where it was given: here by an override.
  EXPECT_TRUE(Mentions(
      error_of(kPlaced, {parse_override("robots.placement.margin=10")}),
      {"test.yaml: robots.placement.margin: 10 m leaves no room", "(set by an override)"}));
}

// ---- overrides --------------------------------------------------------------------------

TEST(SceneOverride, ParsesPathAndValue) {
  const Override o = parse_override("sensing.range=5.5");
  EXPECT_EQ(o.path, "sensing.range");
  EXPECT_EQ(o.value, "5.5");
  EXPECT_EQ(parse_override("outputs.heatmap_times=[1, 2]").value, "[1, 2]");
  EXPECT_EQ(parse_override("name=a=b").value, "a=b");  // the first '=' splits
}

TEST(SceneOverride, MalformedTextFails) {
  for (const char* bad : {"sensing.range", "=5", "sensing..range=5", ".range=5", "range.=5",
                          "range=", "sensing.range=[1, 2", "sen sing=1"}) {
    try {
      parse_override(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const SceneError& e) {
      EXPECT_TRUE(Mentions(e.what(), {bad})) << bad;
    }
  }
}

TEST(SceneOverride, SetsExistingAndNewKeys) {
  const Scene s = load_scene_text(
      kGood, kOrigin,
      {parse_override("sensing.range=5"), parse_override("limits.u_max=0.5"),
       parse_override("outputs.heatmap_times=[2, 4, 8]"), parse_override("mode=paper")});
  EXPECT_EQ(s.sensing.R, 5.0);
  EXPECT_EQ(s.limits.u_max, 0.5);
  EXPECT_EQ(s.outputs.heatmap_times, (std::vector<double>{2, 4, 8}));
  EXPECT_EQ(s.mode, ControlMode::paper);
}

TEST(SceneOverride, CreatesMissingSections) {
  const Scene s = load_scene_text(kMinimal, kOrigin, {parse_override("safety.gamma=4")});
  EXPECT_EQ(s.safety.gamma, 4.0);
  const Scene p = load_scene_text(kPlaced, kOrigin, {parse_override("robots.placement.count=3")});
  EXPECT_EQ(p.robots.size(), 3u);
}

TEST(SceneOverride, IndexesSequences) {
  const Scene s = load_scene_text(
      kGood, kOrigin,
      {parse_override("obstacles.0.radius=2"), parse_override("robots.poses.1.2=0.25")});
  EXPECT_EQ(s.obstacles[0].radius, 2.0);
  EXPECT_EQ(s.obstacles[1].radius, 1.5);
  EXPECT_EQ(s.robots[1].theta, 0.25);
  const Scene t = load_scene_text(kGood, kOrigin,
                                  {parse_override("obstacles.2={centre: [20, 15], radius: 1}")});
  ASSERT_EQ(t.obstacles.size(), 3u);
  EXPECT_EQ(t.obstacles[2].centre, Eigen::Vector2d(20, 15));
}

TEST(SceneOverride, IndexOutOfRangeFails) {
  EXPECT_TRUE(Mentions(error_of(kGood, {parse_override("obstacles.5.radius=2")}),
                       {"test.yaml", "obstacles.5", "out of range"}));
  EXPECT_TRUE(Mentions(error_of(kGood, {parse_override("obstacles.first.radius=2")}),
                       {"test.yaml", "obstacles", "not an index"}));
}

TEST(SceneOverride, UnknownPathFails) {
  EXPECT_TRUE(Mentions(error_of(kGood, {parse_override("sensing.rnage=5")}),
                       {"test.yaml", "sensing.rnage", "unknown key"}));
  EXPECT_TRUE(Mentions(error_of(kGood, {parse_override("colour=red")}),
                       {"test.yaml", "colour", "unknown key"}));
  EXPECT_TRUE(Mentions(error_of(kGood, {parse_override("seed.low=2")}),
                       {"test.yaml", "seed", "single value"}));
}

TEST(SceneOverride, ValueIsValidated) {
  EXPECT_TRUE(Mentions(error_of(kGood, {parse_override("sensing.range=-1")}),
                       {"test.yaml", "sensing.range", "must be > 0", "set by an override"}));
  EXPECT_TRUE(Mentions(error_of(kGood, {parse_override("sensing.range=\"5\"")}),
                       {"test.yaml", "sensing.range", "quoted string"}));
}

// ---- round trip and shipped files -------------------------------------------------------

TEST(SceneRoundTrip, ExplicitPosesScene) {
  const Scene a = load_scene_text(kGood, kOrigin);
  const std::string text = scene_to_yaml(a);
  const Scene b = load_scene_text(text, kOrigin);
  expect_equal(a, b);
  EXPECT_EQ(scene_to_yaml(b), text);
}

TEST(SceneRoundTrip, PlacedSceneWithDefaults) {
  const Scene a = load_scene_text(kPlaced + "sensing: {half_angle_deg: 35}\n", "dir/placed.yaml");
  const Scene b = load_scene_text(scene_to_yaml(a), "dir/placed.yaml");
  expect_equal(a, b);
  EXPECT_EQ(b.name, "placed");
  EXPECT_FALSE(b.placement.has_value());  // the resolved file holds explicit poses
}

TEST(SceneRoundTrip, ProfilesAndKiRules) {
  const std::vector<std::vector<Override>> cases = {
      {parse_override("robots.profile=ideal"), parse_override("avoidance.k_i=tight")},
      {parse_override("robots.profile=husky"), parse_override("robots.track_width=0.6"),
       parse_override("avoidance.k_i=paper")},
      {parse_override("robots.profile=turtlebot3_burger"),
       parse_override("robots.max_wheel_speed=7.5")},
      {parse_override("robots.wheel_separation_multiplier=1.25"),
       parse_override("robots.max_linear_velocity=1.5"),
       parse_override("robots.max_angular_velocity=3.5"),
       parse_override("robots.max_linear_deceleration=5"), parse_override("robots.traction=0.7")},
  };
  for (const auto& ov : cases) {
    const Scene a = load_scene_text(kGood, kOrigin, ov);
    const std::string text = scene_to_yaml(a);
    SCOPED_TRACE(text);
    const Scene b = load_scene_text(text, kOrigin);
    expect_equal(a, b);
    EXPECT_EQ(scene_to_yaml(b), text);
  }
  // The rule's name is written, and every field of the profile with it.
  const std::string text = scene_to_yaml(load_scene_text(kMinimal, kOrigin));
  EXPECT_NE(text.find("k_i: paper"), std::string::npos) << text;
  EXPECT_NE(text.find("profile: jackal"), std::string::npos) << text;
  EXPECT_NE(text.find("track_width: 0.37559"), std::string::npos) << text;
  EXPECT_NE(text.find("wheel_separation_multiplier: 1.5"), std::string::npos) << text;
  EXPECT_NE(text.find("max_angular_velocity: 4"), std::string::npos) << text;
  EXPECT_NE(text.find("max_angular_acceleration: 4"), std::string::npos) << text;
  EXPECT_NE(text.find("traction: 0.8"), std::string::npos) << text;
  const std::string ideal =
      scene_to_yaml(load_scene_text(kMinimal, kOrigin, {parse_override("robots.profile=ideal")}));
  EXPECT_EQ(ideal.find("wheel_radius"), std::string::npos) << ideal;
}

TEST(SceneRoundTrip, ShippedScenes) {
  for (const auto& e : std::filesystem::directory_iterator(COVSIM_SOURCE_DIR "/scenes")) {
    if (e.path().extension() != ".yaml") continue;
    const Scene a = load_scene(e.path().string());
    SCOPED_TRACE(e.path().string());
    expect_equal(a, load_scene_text(scene_to_yaml(a), a.source_path));
  }
}

TEST(SceneFiles, EveryShippedAndTestSceneLoads) {
  int n = 0;
  for (const char* dir : {COVSIM_SOURCE_DIR "/scenes", COVSIM_TEST_DIR "/scenes"}) {
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() != ".yaml") continue;
      ++n;
      try {
        const Scene s = load_scene(e.path().string());
        EXPECT_EQ(s.name, e.path().stem().string());
        EXPECT_FALSE(s.robots.empty());
      } catch (const SceneError& err) {
        ADD_FAILURE() << err.what();
      }
    }
  }
  EXPECT_GE(n, 5);
}

TEST(SceneFiles, PaperScene) {
  const Scene s = load_scene(COVSIM_SOURCE_DIR "/scenes/panagou2015.yaml");
  EXPECT_EQ(s.robots.size(), 5u);
  EXPECT_EQ(s.domain.width(), 25.0);
  EXPECT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.coverage.c_star, 0.7);
  EXPECT_EQ(s.sensing.R, 6.0);
  EXPECT_DOUBLE_EQ(s.sensing.alpha, kPi / 6);
  EXPECT_DOUBLE_EQ(s.avoidance.beta, kPi / 12);
  EXPECT_EQ(s.avoidance.r, 3.0);
  EXPECT_TRUE(s.supervisor.enabled);
  EXPECT_TRUE(s.stop_when_covered);
  EXPECT_EQ(s.duration, 600.0);
  const Scene local = load_scene(COVSIM_SOURCE_DIR "/scenes/panagou2015_local.yaml");
  EXPECT_FALSE(local.supervisor.enabled);
  EXPECT_EQ(local.duration, 250.0);
  for (std::size_t i = 0; i < s.robots.size(); ++i)
    EXPECT_EQ(s.robots[i].x, local.robots[i].x);  // same start
  const Scene crowded = load_scene(COVSIM_SOURCE_DIR "/scenes/crowded.yaml");
  EXPECT_EQ(crowded.robots.size(), 12u);
  EXPECT_EQ(crowded.mode, ControlMode::safe);
}

TEST(SceneFiles, SmallTestScene) {
  const Scene s = load_scene(COVSIM_TEST_DIR "/scenes/small.yaml");
  EXPECT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.domain.width(), 10.0);
  EXPECT_EQ(s.grid_resolution, 0.1);
  EXPECT_EQ(s.duration, 5.0);
}

}  // namespace
}  // namespace covsim

// ---- hostile input: absurd values, huge lists, bombs, odd files ---------------------------

namespace covsim {
namespace {

TEST(SceneHostile, AbsurdFiniteValuesAreRefusedByRange) {
  const std::pair<const char*, const char*> cases[] = {
      {"sensing.range=1e300", "sensing.range"},
      {"coverage.c_star=1e300", "coverage.c_star"},
      {"coverage.k_u=1e300", "coverage.k_u"},
      {"coverage.k_omega=1e300", "coverage.k_omega"},
      {"avoidance.k_i=1e300", "avoidance.k_i"},
      {"avoidance.r=1e300", "avoidance.r"},
      {"safety.gamma=1e300", "safety.gamma"},
      {"supervisor.cruise_speed=1e300", "supervisor.cruise_speed"},
      {"limits.u_max=1e300", "limits.u_max"},
      {"robots.poses.0=[2, 3, 1e300]", "robots.poses.0.2"},
      {"robots.mass=1e300", "robots.mass"},
      {"robots.wheel_radius=1e300", "robots.wheel_radius"},
      {"robots.track_width=1e300", "robots.track_width"},
      {"robots.max_wheel_speed=1e300", "robots.max_wheel_speed"},
      {"robots.max_linear_acceleration=1e300", "robots.max_linear_acceleration"},
      {"robots.max_angular_acceleration=1e300", "robots.max_angular_acceleration"},
      {"domain.max=[1e300, 20]", "domain.max.0"},
      {"outputs.record_every=1e300", "outputs.record_every"},
      {"time={dt: 2, duration: 1000}", "time.dt"},
  };
  for (const auto& [override_text, field] : cases) {
    const std::string msg = error_of(kGood, {parse_override(override_text)});
    EXPECT_TRUE(Mentions(msg, {"test.yaml", field, "must be at most"})) << override_text;
  }
}

// A body wider than D fits nowhere: the message names robots.body_radius and its bound, not
// the placement margin or a pose that only inherit the problem.
TEST(SceneHostile, BodyTooLargeForTheDomainIsNamedAsTheBodys) {
  for (const std::string& scene : {kGood, kPlaced}) {
    const std::string msg = error_of(scene, {parse_override("robots.body_radius=1e3")});
    EXPECT_TRUE(Mentions(msg, {"test.yaml: robots.body_radius: 1000 m does not fit",
                               "at most half the domain's shorter side", "(set by an override)"}));
    EXPECT_EQ(msg.find("margin"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("robots.poses"), std::string::npos) << msg;
  }
  EXPECT_TRUE(Mentions(error_of(kGood, {parse_override("robots.body_radius=1e3")}),
                       {"25 x 20 m domain", "(10 m)"}));
  // Given in the file: named with its line.
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "body_radius:", "body_radius: 1e3")),
                       {"test.yaml:17: robots.body_radius: 1000 m"}));
  // Exactly half fits one pose at the centre, but leaves placed robots no room.
  EXPECT_TRUE(Mentions(error_of(kPlaced, {parse_override("robots.body_radius=10")}),
                       {"robots.body_radius: 10 m leaves no room to place robots",
                        "less than half the domain's shorter side (10 m)"}));
  // A body that sets the robots' spacing is named as what to lower.
  const std::string spaced = error_of(kPlaced, {parse_override("robots.body_radius=4")});
  EXPECT_TRUE(Mentions(spaced, {"robots.placement", "8 m (2 x robots.body_radius) apart",
                                "margin (robots.body_radius)", "lower count, robots.body_radius"}));
  EXPECT_EQ(spaced.find("clearance ("), std::string::npos) << spaced;
  // The margin's own fault is still the margin's, at its line.
  EXPECT_TRUE(Mentions(error_of(with_line(kPlaced, "placement:",
                                          "placement: {count: 8, clearance: 3.2, margin: 10}")),
                       {"test.yaml:6: robots.placement.margin: 10 m leaves no room inside the "
                        "20 x 20 m domain"}));
}

// The heading is the pose's third entry: its bound is said once, in radians, as pi's multiple.
TEST(SceneHostile, HeadingBoundIsSaidInRadians) {
  const std::string high = error_of(kGood, {parse_override("robots.poses.0=[2, 3, 1e300]")});
  EXPECT_TRUE(Mentions(high, {"robots.poses.0.2: must be at most 12.566370614359172 rad (4 pi), "
                              "got 1e+300"}));
  EXPECT_EQ(high.find("m, m"), std::string::npos) << high;
  EXPECT_TRUE(Mentions(error_of(with_line(kGood, "- [2, 3, 0.5]", "- [2, 3, -13]")),
                       {"test.yaml:20: robots.poses.0.2: must be >= -12.566370614359172 rad "
                        "(-4 pi), got -13"}));
  EXPECT_TRUE(Mentions(error_of(kGood, {parse_override("render.camera.pitch=2")}),
                       {"render.camera.pitch", "rad (-pi/2, pi/2), got 2"}));
}

// Nesting that yaml-cpp would recurse into is refused before it parses, at the bracket that
// goes too deep; what its own guard catches (block nesting) is said as nesting too.
TEST(SceneHostile, DeepNestingIsNamedWithItsLineAndColumn) {
  const std::string flow = error_of("name: " + std::string(100000, '['));
  EXPECT_EQ(flow.rfind("test.yaml:1:71: ", 0), 0u) << flow;
  EXPECT_TRUE(Mentions(flow, {"nested deeper than 64 levels"}));
  const std::string closed =
      error_of(kMinimal + "obstacles:\n  - " + std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_EQ(closed.rfind("test.yaml:7:69: ", 0), 0u) << closed;
  // Brackets in comments, quotes and block scalars are text.
  const std::string many(100, '[');
  EXPECT_EQ(error_of(kMinimal + "# " + many + "\n"), "");
  EXPECT_TRUE(Mentions(error_of(kMinimal + "name: \"" + many + "\"\n"),
                       {"test.yaml:6: name: must be a non-empty folder name"}));
  EXPECT_TRUE(Mentions(error_of(kMinimal + "name: '" + many + "'\n"), {"folder name"}));
  EXPECT_TRUE(Mentions(error_of(kMinimal + "name: |\n  " + many + "\n  " + many + "\n"),
                       {"test.yaml:6: name: must be a non-empty folder name"}));
  EXPECT_TRUE(Mentions(error_of(kMinimal + "name: a" + many + "\n"), {"folder name"}));
  // Lists in lists by indentation: yaml-cpp's guard, with its line.
  std::string dashes = kMinimal + "obstacles:\n  ";
  for (int i = 0; i < 700; ++i) dashes += "- ";
  const std::string block = error_of(dashes + "x\n");
  EXPECT_EQ(block.rfind("test.yaml:7:", 0), 0u) << block;
  EXPECT_TRUE(Mentions(block, {"lists and maps nested deeper than 499 levels"}));
  // An override's value too.
  EXPECT_TRUE(Mentions(error_of(kMinimal, {{"seed", std::string(1000, '[')}}),
                       {"override 'seed", "nested deeper than 499 levels"}));
}

TEST(SceneHostile, RuleKiThatWouldBeAbsurdIsRefused) {
  const std::string yaml =
      with_line(with_line(kGood, "avoidance:", "avoidance: {r: 3, k_i: paper}"),
                "coverage:", "coverage: {c_star: 1000, k_u: 100}");
  EXPECT_TRUE(Mentions(error_of(yaml), {"avoidance.k_i", "bound (27a)", "m/s"}));
  const std::string tight =
      with_line(with_line(kGood, "avoidance:", "avoidance: {r: 3, k_i: tight}"),
                "coverage:", "coverage: {c_star: 1000, k_u: 100}");
  EXPECT_TRUE(Mentions(error_of(tight), {"avoidance.k_i", "tight bound", "m/s"}));
}

TEST(SceneHostile, LongListsAreRefusedWithTheirLength) {
  std::string times = "[";
  for (int i = 0; i <= 10000; ++i) times += (i ? ", " : "") + std::to_string(i % 5);
  times += "]";
  EXPECT_TRUE(Mentions(error_of(kGood, {{"outputs.heatmap_times", times}}),
                       {"outputs.heatmap_times", "10001 entries", "10000"}));
  std::string obstacles = "obstacles:\n";
  for (int i = 0; i <= 10000; ++i) obstacles += "  - {centre: [5, 5], radius: 0.1}\n";
  EXPECT_TRUE(
      Mentions(error_of(kMinimal + obstacles), {"test.yaml:7:", "obstacles", "10001 entries"}));
}

TEST(SceneHostile, ObstacleWhollyOutsideTheDomainIsRefused) {
  EXPECT_TRUE(Mentions(error_of(kMinimal + "obstacles: [{centre: [50, 5], radius: 1}]\n"),
                       {"obstacles.0.centre", "wholly outside the domain"}));
  // One that reaches into D is fine.
  EXPECT_EQ(error_of(kMinimal + "obstacles: [{centre: [10.5, 5], radius: 1}]\n"), "");
}

TEST(SceneHostile, AliasBombInAnOverrideIsRefused) {
  const std::string bomb =
      "{a: &a [x, x, x, x, x, x, x, x, x, x], b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a], "
      "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b], d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, "
      "*c], "
      "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d], f: [*e, *e, *e, *e, *e, *e, *e, *e, *e, "
      "*e]}";
  EXPECT_TRUE(Mentions(error_of(kGood, {{"outputs", bomb}}),
                       {"override 'outputs'", "more than 100000 YAML nodes"}));
}

TEST(SceneHostile, ASecondYamlDocumentIsRefused) {
  EXPECT_TRUE(
      Mentions(error_of(kMinimal + "---\nseed: 4\n"), {"test.yaml:6:", "a second YAML document"}));
  EXPECT_TRUE(
      Mentions(error_of(kMinimal + "...\nseed: 4\n"), {"test.yaml:7:", "a second YAML document"}));
  // A marker before the only document is fine.
  EXPECT_EQ(error_of("---\n" + kMinimal), "");
  // A lone ',' once hung yaml-cpp's LoadAll (found by the fuzzer): now an answer.
  EXPECT_TRUE(Mentions(error_of(","), {"test.yaml"}));
}

TEST(SceneHostile, HeatmapSizeIsCheckedAtTheDefaultScaleToo) {
  const std::string big =
      with_line(with_line(kMinimal, "domain:", "domain: {min: [0, 0], max: [1000, 1000]}"),
                "grid:", "grid: {resolution: 1}");
  EXPECT_TRUE(
      Mentions(error_of(big), {"outputs.pixels_per_metre", "(the default)", "more than 1e8"}));
}

TEST(SceneHostile, FlatMeshesAreRefusedNamingFileAndField) {
  EXPECT_TRUE(Mentions(mesh_error("../io/assets/quad.obj"), {"robots.mesh", "quad.obj"}));
  EXPECT_TRUE(Mentions(mesh_error("../io/assets/tilted_plane.obj"),
                       {"robots.mesh", "tilted_plane.obj", "flat"}));
}

TEST(SceneHostile, NonRegularAndHugeFilesAreRefusedBeforeReading) {
  try {
    load_scene("/dev/zero");
    FAIL() << "expected an error";
  } catch (const SceneError& e) {
    EXPECT_TRUE(Mentions(e.what(), {"/dev/zero", "not a regular file"}));
  }
  const std::filesystem::path big = std::filesystem::temp_directory_path() /
                                    ("covsim_scene_big_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(big);
    out << kMinimal << "#" << std::string(17u << 20, 'x') << "\n";
  }
  try {
    load_scene(big.string());
    ADD_FAILURE() << "expected an error";
  } catch (const SceneError& e) {
    EXPECT_TRUE(Mentions(e.what(), {big.string().c_str(), "bytes, more than"}));
  }
  std::filesystem::remove(big);
}

TEST(SceneHostile, AFileOfDataRatherThanSettingsIsRefusedBeforeParsing) {
  std::string times = "outputs: {heatmap_times: [";
  for (int i = 0; i <= 200000; ++i) times += "1,";
  times += "1]}\n";
  EXPECT_TRUE(Mentions(error_of(kMinimal + times),
                       {"test.yaml", "list entries and lines, more than 200000"}));
}

TEST(SceneHostile, ImpossiblyDenseGridNamesTheField) {
  // A resolution that is not a divisor is named; one that is would be caught by the memory check.
  EXPECT_TRUE(Mentions(error_of(kMinimal, {parse_override("grid.resolution=1e-300")}),
                       {"grid.resolution", "cells along the domain width, more than 1e8"}));
}

}  // namespace
}  // namespace covsim

// ---- the key table and what is made from it ----------------------------------------------

namespace covsim {
namespace {

TEST(SceneKeys, TheReferenceDocumentIsTheTable) {
  const std::string doc = read_file(std::string(COVSIM_SOURCE_DIR) + "/docs/scene-reference.md");
  EXPECT_EQ(doc, scene_reference_markdown())
      << "docs/scene-reference.md is stale: build/release/covsim reference > "
         "docs/scene-reference.md";
  for (const std::string& path : scene_key_paths()) {
    if (path.size() > 4 && path.compare(path.size() - 4, 4, "_deg") == 0)
      continue;  // spelled in its key's row
    EXPECT_NE(doc.find("| `" + path + "` |"), std::string::npos) << path;
  }
}

TEST(SceneKeys, EveryKeyOfTheResolvedSceneIsInTheTable) {
  // Each key the writer emits must be one the reader accepts and the reference lists.
  const Scene s = load_scene_text(kGood, kOrigin);
  const YAML::Node root = YAML::Load(scene_to_yaml(s));
  const std::vector<std::string> paths = scene_key_paths();
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n,
                                                                        const std::string& at) {
    if (!n.IsMap()) {
      EXPECT_NE(std::find(paths.begin(), paths.end(), at), paths.end()) << at;
      return;
    }
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      walk(it->second, at.empty() ? key : at + "." + key);
    }
  };
  walk(root, "");
}

TEST(SceneKeys, DefaultsFileLoadsAndHoldsEveryKey) {
  const std::string yaml = default_scene_yaml();
  const Scene s = load_scene_text(yaml, "defaults.yaml");
  const Scene plain;
  EXPECT_EQ(s.sensing.R, plain.sensing.R);
  EXPECT_EQ(s.coverage.k_u, plain.coverage.k_u);
  EXPECT_EQ(s.supervisor.window, plain.supervisor.window);
  EXPECT_EQ(s.render.camera.width, plain.render.camera.width);
  EXPECT_EQ(s.avoidance.R_d, s.sensing.R);
  for (const std::string& path : scene_key_paths()) {
    const std::string leaf = path.substr(path.rfind('.') + 1);
    if (path.find('*') != std::string::npos || path.find("placement") != std::string::npos ||
        (leaf.size() > 4 && leaf.compare(leaf.size() - 4, 4, "_deg") == 0) || path == "name" ||
        path == "avoidance.detection_radius" || path == "avoidance.beta" ||
        path.rfind("limits.", 0) == 0) {
      continue;  // documented in the file's comments: alternatives and defaults that follow others
    }
    EXPECT_NE(yaml.find(leaf + ":"), std::string::npos) << path;
  }
}

TEST(SceneKeys, UnknownKeysAreNamedWithWhatIsAllowedFromTheTable) {
  EXPECT_TRUE(Mentions(error_of(kMinimal + "physics: {substeps: 3}\n"),
                       {"physics.substeps", "unknown key", "substep_hz, walls, wall_height"}));
  EXPECT_TRUE(
      Mentions(error_of(kMinimal + "obstacles: [{centre: [5, 5], radius: 1, colour: red}]\n"),
               {"obstacles.0.colour", "unknown key", "centre, radius, height"}));
}

TEST(SceneKeys, ResolvedSceneNamesShippedMeshesByAssetName) {
  const Scene s = load_scene_text(kGood, kOrigin);
  const std::string text = scene_to_yaml(s);
  EXPECT_NE(text.find("mesh: robot.obj"), std::string::npos) << text;
  EXPECT_NE(text.find("obstacle_mesh: cylinder.obj"), std::string::npos) << text;
  // Read back from a folder where no robot.obj lies: the asset path finds it.
  const Scene b = load_scene_text(text, "/nonexistent/run/scene.yaml");
  EXPECT_EQ(b.robot_mesh, s.robot_mesh);
}

}  // namespace
}  // namespace covsim

namespace covsim {
namespace {

TEST(SceneRender, OverviewTakesDsAspectUnlessBothSidesAreGiven) {
  // D is 25 x 20: 800 px on the longer side, 640 on the other.
  Scene s = load_scene_text(kGood, kOrigin);
  EXPECT_EQ(s.render.overview_width, 800);
  EXPECT_EQ(s.render.overview_height, 640);
  s = load_scene_text(kGood, kOrigin, {{"render.overview_size.width", "501"}});
  EXPECT_EQ(s.render.overview_width, 501);
  EXPECT_EQ(s.render.overview_height, 400);  // 400.8, to even
  s = load_scene_text(kGood, kOrigin, {{"render.overview_size.height", "300"}});
  EXPECT_EQ(s.render.overview_width, 376);  // 375, to even
  s = load_scene_text(
      kGood, kOrigin,
      {{"render.overview_size.width", "300"}, {"render.overview_size.height", "90"}});
  EXPECT_EQ(s.render.overview_width, 300);
  EXPECT_EQ(s.render.overview_height, 90);
  // The resolved sizes are written back and read as given.
  const Scene again = load_scene_text(scene_to_yaml(s), kOrigin);
  EXPECT_EQ(again.render.overview_width, 300);
  EXPECT_EQ(again.render.overview_height, 90);
}

TEST(SceneRender, BadOverviewSizesAndPlaybackSpeedsAreNamed) {
  EXPECT_TRUE(Mentions(error_of(kGood, {{"render.overview_size.width", "400.5"}}),
                       {"render.overview_size.width", "whole number"}));
  EXPECT_TRUE(Mentions(error_of(kGood, {{"render.overview_size.height", "8"}}),
                       {"render.overview_size.height"}));
  EXPECT_TRUE(Mentions(error_of(kGood, {{"render.overview_size.width", "1e9"}}),
                       {"render.overview_size.width"}));
  EXPECT_TRUE(
      Mentions(error_of(kGood, {{"render.playback_speed", "0"}}), {"render.playback_speed"}));
  EXPECT_TRUE(
      Mentions(error_of(kGood, {{"render.playback_speed", "-2"}}), {"render.playback_speed"}));
  EXPECT_TRUE(
      Mentions(error_of(kGood, {{"render.playback_speed", ".nan"}}), {"render.playback_speed"}));
  // 10 frames a simulated second at 100x would be a 1000 fps video.
  EXPECT_TRUE(Mentions(error_of(kGood, {{"render.playback_speed", "100"}}),
                       {"render.playback_speed", "240"}));
  EXPECT_TRUE(Mentions(error_of(kGood, {{"render.rate", "0.1"}, {"render.playback_speed", "0.5"}}),
                       {"render.playback_speed", "0.1"}));
  EXPECT_NO_THROW(load_scene_text(kGood, kOrigin, {{"render.playback_speed", "10"}}));
  EXPECT_TRUE(Mentions(error_of(kGood, {{"render.samples", "-1"}}), {"render.samples"}));
  EXPECT_TRUE(Mentions(error_of(kGood, {{"render.samples", "17"}}), {"render.samples"}));
}

}  // namespace
}  // namespace covsim
