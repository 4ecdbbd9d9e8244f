// A scene: everything that defines a run, as plain data, and its loader. The loader never
// exits; it throws SceneError with a message that names the file, line, field and reason.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "covsim/core/avoidance.hpp"
#include "covsim/core/camera.hpp"
#include "covsim/core/coverage_law.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/mesh.hpp"
#include "covsim/core/robot_profile.hpp"
#include "covsim/core/safety.hpp"
#include "covsim/core/sensing.hpp"
#include "covsim/core/supervisor.hpp"
#include "covsim/core/team.hpp"
#include "covsim/io/gnuplot.hpp"

namespace covsim {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ControlMode { paper, safe };
enum class WorldKind { kinematic, bullet };
/// The scene's controller (the `controller:` key): the paper's, or one of two baselines.
enum class ControllerKind { paper, isotropic, lawnmower, voronoi };
const char* to_string(ControllerKind c);
/// How avoidance.k_i was given: `paper` (k_i_margin x bound (27a)), `tight` (k_i_margin x the
/// tight bound, tight_backing_speed_bound), or a number.
enum class KiRule { paper, tight, number };
/// Where the switching strategy's forward-cone neighbours come from: the poses (ground truth)
/// or each robot's rendered depth and body-id images.
enum class PerceptionSource { poses, camera };

/// Random placement of `count` robots inside D, at least `margin` from D's edges and
/// `clearance` from obstacle surfaces, uniform headings; seeded by the scene. Robots are placed
/// at least max(clearance, avoidance.detection_radius) apart, so that none starts inside
/// another's avoidance zone; where D cannot hold that, at least `clearance` apart, with a
/// warning. The poses are drawn by core/placement.hpp.
struct Placement {
  int count = 0;
  double clearance = 3.5;
  double margin = 1.0;
};

/// Settings of the Bullet world.
struct Physics {
  double substep_hz = 240.0;  ///< fixed physics substeps per second
  bool walls = true;          ///< static walls on D's boundary (the paper has none)
  double wall_height = 0.5;   ///< m
};

/// Camera frames and videos (src/render draws them, src/io writes them).
struct RenderSettings {
  bool enabled = true;
  double rate = 10.0;           ///< frames per second of simulated time
  bool overview = true;         ///< the top-down view with the coverage map
  bool robots = true;           ///< every robot's forward camera
  bool png = false;             ///< PNG sequences under frames/
  bool video = true;            ///< video/overview.mp4 and video/robots.mp4 (a mosaic)
  bool depth = false;           ///< 16-bit depth PNGs (mm) under frames/robot_<i>_depth/
  bool tint_ground = false;     ///< robot cameras see their own coverage map on the ground
  std::string codec = "avc1";   ///< first choice of video codec: avc1 (H.264), mp4v or MJPG
  double playback_speed = 1.0;  ///< simulated seconds a video second shows (10: ten times faster)
  int samples = 0;              ///< multisampling: samples per pixel (1: none, 0: by device)
  CameraSpec camera;            ///< every robot's forward camera
  int overview_width = 800;     ///< resolved at load: D's aspect unless both sides are given
  int overview_height = 800;
  std::string obstacle_mesh;  ///< unit cylinder for rendering, absolute
};

struct Limits {
  std::optional<double> u_max;      ///< m/s
  std::optional<double> omega_max;  ///< rad/s
};

struct Outputs {
  double record_every = 0.1;          ///< s of sim time between CSV rows
  std::vector<double> heatmap_times;  ///< s; the final map is always written
  bool robot_heatmaps = true;         ///< each robot's own map at the end
  bool replay = true;                 ///< replay.html and its coverage keyframes
  bool plots = true;
  PlotFormats plot_formats = PlotFormats::png_svg;  ///< the plots' files beside their PNGs
  int heatmap_pixels_per_metre = 20;
};

struct Scene {
  std::string name;         ///< output folder name; defaults to the file's stem
  std::string source_path;  ///< the file it came from
  std::uint64_t seed = 1;
  ControlMode mode = ControlMode::paper;
  ControllerKind controller = ControllerKind::paper;
  WorldKind world = WorldKind::bullet;

  Domain domain;
  double grid_resolution = 0.05;   ///< m
  double dt = 0.01;                ///< s
  double duration = 100.0;         ///< s
  bool stop_when_covered = false;  ///< end the run once E <= covered_threshold
  double covered_threshold = 0.01;

  SensingParams sensing;
  bool occlusion = false;           ///< a cell counts only where the camera sees it
  bool occluded_by_robots = false;  ///< with occlusion: other robots block the view too
  CoverageParams coverage;
  LawMap law_map = LawMap::own;
  AvoidanceParams avoidance;  ///< k_i resolved (from its rule when the file names one)
  PerceptionSource perception = PerceptionSource::poses;
  double perception_rate = 20.0;    ///< camera perception frames a simulated second
  KiRule k_i_rule = KiRule::paper;  ///< what avoidance.k_i said; paper and tight are written back
  double k_i_margin = 1.1;          ///< k_i = margin * bound for the paper and tight rules
  SafetyParams safety;
  SupervisorParams supervisor;
  Limits limits;

  /// The platform (robots.profile, default jackal) with the scene's overrides of its fields
  /// applied; its body_radius and mass are the robots'.
  RobotProfile profile = *find_profile("jackal");
  std::string robot_mesh;  ///< chassis mesh file, absolute (checked to load at scene load)
  /// The meshes as read when the scene was loaded, shared by its copies, so that the Bullet
  /// world and the renderer parse no file again; null where not loaded (the obstacle mesh with
  /// render.enabled false), then the file is read where it is needed.
  std::shared_ptr<const TriangleMesh> robot_mesh_data, obstacle_mesh_data;
  double robot_friction = 0.5;
  int rear_rays = 16;
  /// rad: a robot whose initial heading lies on one of the grid's mirror axes (a multiple of
  /// pi/4) starts turned by a seeded draw in [-heading_jitter, heading_jitter]; 0 keeps every
  /// pose exactly as given. On such an axis the robot's own print is mirror-symmetric about
  /// its heading, law (11)'s omega is exactly zero and the robot can only creep along its axis.
  double heading_jitter = 1e-3;
  Physics physics;
  std::vector<Pose> robots;  ///< resolved initial poses (placement applied)
  std::optional<Placement> placement;
  std::vector<Obstacle> obstacles;

  Outputs outputs;
  RenderSettings render;

  /// What loading found worth telling but not refusing (a placement that had to fall back to
  /// robots.placement.clearance, ...): one sentence each, for the log and summary.json. Not
  /// part of the settings: scene_to_yaml and scene_hash ignore it.
  std::vector<std::string> warnings;
};

/// A `key.path=value` override applied to the YAML tree before validation.
struct Override {
  std::string path;
  std::string value;
};
Override parse_override(const std::string& text);

/// Loads, applies overrides, validates and resolves (placement, the k_i rule) a scene file.
Scene load_scene(const std::string& path, const std::vector<Override>& overrides = {});
/// Same from YAML text; `origin` names the source in messages.
Scene load_scene_text(const std::string& yaml, const std::string& origin,
                      const std::vector<Override>& overrides = {});

/// The resolved scene as YAML that load_scene_text reads back to an equal Scene.
std::string scene_to_yaml(const Scene& s);

/// 16 hex digits of a hash (64-bit FNV-1a) of the resolved scene without its comments, so
/// that the same settings give the same hash whichever file they came from.
std::string scene_hash(const Scene& s);

}  // namespace covsim
