#include "covsim/app/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "covsim/app/camera_perception.hpp"
#include "covsim/app/render_options.hpp"
#include "covsim/core/isotropic_controller.hpp"
#include "covsim/core/lawnmower.hpp"
#include "covsim/core/paper_controller.hpp"
#include "covsim/core/safety.hpp"
#include "covsim/core/sector.hpp"
#include "covsim/core/unicycle.hpp"
#include "covsim/core/voronoi_controller.hpp"
#include "covsim/io/mesh_loader.hpp"
#include "covsim/io/run_log.hpp"
#include "covsim/world/bullet_world.hpp"
#include "covsim/world/kinematic_world.hpp"

namespace covsim {

namespace {

std::unique_ptr<World> make_world(const Scene& s) {
  switch (s.world) {
    case WorldKind::kinematic:
      return std::make_unique<KinematicWorld>(
          s.robots, s.profile.body_radius, s.obstacles,
          s.physics.walls ? std::optional<Domain>(s.domain) : std::nullopt);
    case WorldKind::bullet: {
      RobotBody body{s.robot_mesh_data ? *s.robot_mesh_data : load_mesh(s.robot_mesh),
                     s.profile.body_radius, s.profile.mass, s.robot_friction, std::nullopt};
      if (!s.profile.ideal) {
        RobotDrive drive;
        // The motors' peak force serves braking as well as speeding up: the larger limit.
        drive.max_linear_acceleration =
            std::max(s.profile.max_linear_acceleration, s.profile.max_linear_deceleration);
        drive.max_angular_acceleration = s.profile.max_angular_acceleration;
        drive.traction = s.profile.traction;
        body.drive = drive;
      }
      const BulletConfig config{s.physics.substep_hz, s.physics.walls, s.domain,
                                s.physics.wall_height};
      return std::make_unique<BulletWorld>(s.robots, body, s.obstacles, config);
    }
  }
  return nullptr;
}

// The Bullet world's walls on D's boundary, when the scene has them.
constexpr std::size_t kWalls = 4;

// Robots farther apart than this are not each other's neighbours: beyond R_d no branch of
// the strategy looks at them, and the extra metre keeps every barrier of the safety layer
// that could bind within one step (|u| <= k_i ~ 10 m/s, dt ~ 0.01 s).
double neighbour_radius(const Scene& s) { return s.avoidance.R_d + 1.0; }

OcclusionParams occlusion_params(const Scene& s) {
  return {s.occluded_by_robots, s.profile.body_radius, s.render.camera.mount_x};
}

double clamp_abs(double v, double limit, std::int64_t& binds) {
  if (std::abs(v) <= limit) return v;
  ++binds;
  return std::copysign(limit, v);
}

bool finite(const Command& c) { return std::isfinite(c.u) && std::isfinite(c.omega); }

}  // namespace

std::unique_ptr<Controller> make_controller(const Scene& s) {
  if (s.controller == ControllerKind::lawnmower) {
    LawnmowerParams p;
    p.domain = s.domain;
    p.obstacles = s.obstacles;
    p.sensing = s.sensing;
    p.c_star = s.coverage.c_star;
    p.cruise_speed = s.supervisor.cruise_speed;
    p.heading_gain = s.supervisor.heading_gain;
    p.turn_rate = s.supervisor.turn_rate;
    p.arrive_tolerance = s.supervisor.arrive_tolerance;
    p.body_radius = s.profile.body_radius;
    p.obstacle_clearance = s.supervisor.obstacle_clearance;
    p.completion = s.supervisor;
    p.completion.line_of_sight = s.occlusion;
    p.seed = s.seed;
    p.avoidance = s.avoidance;
    p.safe_mode = s.mode == ControlMode::safe;
    return std::make_unique<LawnmowerController>(p, s.robots.size());
  }
  if (s.controller == ControllerKind::voronoi) {
    VoronoiParams p;
    p.domain = s.domain;
    p.sensing = s.sensing;
    p.obstacles = s.obstacles;
    p.avoidance = s.avoidance;
    p.safe_mode = s.mode == ControlMode::safe;
    p.cruise_speed = s.supervisor.cruise_speed;
    p.heading_gain = s.supervisor.heading_gain;
    p.turn_rate = s.supervisor.turn_rate;
    p.obstacle_clearance = s.supervisor.obstacle_clearance;
    p.edge_clearance = s.supervisor.edge_clearance;
    p.arrive_tolerance = s.supervisor.arrive_tolerance;
    p.min_region_area = s.supervisor.min_region_area;
    p.line_of_sight = s.occlusion;
    return std::make_unique<VoronoiController>(p, s.robots.size());
  }
  PaperControllerParams p;
  p.coverage = s.coverage;
  p.avoidance = s.avoidance;
  p.supervisor = s.supervisor;
  p.supervisor.line_of_sight = s.occlusion;
  p.sensing = s.sensing;
  p.domain = s.domain;
  p.obstacles = s.obstacles;
  p.safe_mode = s.mode == ControlMode::safe;
  p.seed = s.seed;
  if (s.controller == ControllerKind::isotropic)
    return std::make_unique<IsotropicController>(p, s.robots.size());
  return std::make_unique<PaperController>(p, s.robots.size());
}

Simulation::Simulation(const Scene& scene, int threads, std::optional<int> device)
    : Simulation(scene, SimulationOptions{threads, device, false, nullptr}) {}

Simulation::Simulation(const Scene& scene, const SimulationOptions& opt)
    : scene_(scene),
      threads_(std::max(1, opt.threads)),
      world_(make_world(scene)),
      team_(make_grid(scene.domain, scene.grid_resolution), scene.obstacles, scene.robots.size(),
            scene.sensing, scene.coverage, scene.law_map,
            opt.dense_own_maps ? CoverageMap::Layout::dense : CoverageMap::Layout::tiled),
      controller_(make_controller(scene)),
      waypoints_(scene.robots.size()),
      grid_(neighbour_radius(scene)),
      neighbours_(scene.robots.size()),
      rear_(scene.robots.size()),
      obstacle_grid_(neighbour_radius(scene)),
      patch_uncovered_(scene.robots.size(), std::numeric_limits<std::int64_t>::max()),
      deadlock_(scene.robots.size()) {
  const std::size_t n = scene.robots.size();
  obstacle_grid_.build(scene.obstacles);
  // sensing.occluded_by_robots without sensing.occlusion changes nothing (its key says "with
  // sensing.occlusion").
  if (scene.occlusion)
    team_.set_occlusion(scene.obstacles, occlusion_params(scene), OcclusionUse::footprint);
  counters_.min_pair_distance = std::numeric_limits<double>::infinity();
  counters_.min_obstacle_clearance = std::numeric_limits<double>::infinity();
  if (scene.perception == PerceptionSource::camera)
    perception_ = std::make_unique<CameraPerception>(
        scene_, opt.renderer ? opt.renderer : open_renderer(scene_, false, opt.device));
  measure();
  record_.robots.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    record_.robots[i].pose = scene.robots[i];
    record_.robots[i].e = team_.own_map(i).error();
  }
  finish_record();
}

Simulation::~Simulation() = default;

void Simulation::audit_occlusion() {
  if (!scene_.occlusion)
    team_.set_occlusion(scene_.obstacles, occlusion_params(scene_), OcclusionUse::audit);
}

void Simulation::sense(std::vector<Pose>& poses) {
  const std::size_t n = world_->robot_count();
  poses = record_.poses;  // where the last step left them
  // The rear proximity fan spans the rear footprint: the forward sector mirrored about the
  // body y axis, half-angle alpha, range R. All robots' rays go in one batch.
  const int m = scene_.rear_rays;
  const std::vector<double> bearings = rear_fan_bearings(scene_.sensing.alpha, m);
  rays_.resize(n * static_cast<std::size_t>(m));
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < m; ++k) {
      const double a = poses[i].theta + bearings[static_cast<std::size_t>(k)];
      Ray& r = rays_[i * static_cast<std::size_t>(m) + static_cast<std::size_t>(k)];
      r.origin = poses[i].position();
      r.direction = {std::cos(a), std::sin(a)};
      r.max_range = scene_.sensing.R;
      r.ignore_robot = static_cast<int>(i);
    }
  }
  world_->cast_rays(rays_, hits_);
  // In safe mode D's edge is a wall whether or not the world has one: the barrier keeps the
  // body inside D, so the rear rule must see the edge too, or a robot told to back away
  // would be held at the edge for good.
  if (scene_.mode == ControlMode::safe) {
    for (std::size_t k = 0; k < rays_.size(); ++k) {
      const std::optional<double> edge = distance_to_edge(rays_[k]);
      if (edge && (!hits_[k].range || *edge < *hits_[k].range))
        hits_[k] = {edge, HitKind::wall, -1};
    }
  }
  // The neighbour grid was built by measure() over these very positions.
  for (std::size_t i = 0; i < n; ++i) {
    rear_[i].resize(static_cast<std::size_t>(m));
    for (int k = 0; k < m; ++k) {
      const std::size_t idx = i * static_cast<std::size_t>(m) + static_cast<std::size_t>(k);
      rear_[i][static_cast<std::size_t>(k)] = {wrap_angle(bearings[static_cast<std::size_t>(k)]),
                                               hits_[idx].range, hits_[idx].kind, hits_[idx].id};
    }
    // Neighbours from poses, as the paper assumes; obstacles are neighbours that do not move,
    // within the same radius of their surface as robots are of their centre.
    std::vector<Neighbour>& nb = neighbours_[i];
    nb.clear();
    grid_.neighbours(i, near_);
    for (std::size_t j : near_)
      nb.push_back({poses[j].position(), world_->velocity(j), 0.0, poses[j].theta,
                    static_cast<int>(j), false});
    obstacle_grid_.near(poses[i].position(), neighbour_radius(scene_), near_obstacles_);
    for (std::size_t o : near_obstacles_) {
      nb.push_back({scene_.obstacles[o].centre, Eigen::Vector2d::Zero(), scene_.obstacles[o].radius,
                    0.0, static_cast<int>(o), true});
    }
  }
  // With the camera the strategy sees in its cone what the last perception frame detected
  // (held between frames), and outside it what it did before: the camera's field is the cone,
  // and the obstacles' surface rule also bounds backing towards an obstacle behind. The
  // neighbours above, from the poses, stay the safety layer's.
  if (perception_) {
    velocities_.resize(n);
    for (std::size_t j = 0; j < n; ++j) velocities_[j] = world_->velocity(j);
    perception_->update(t_, poses, velocities_);
    strategy_neighbours_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      strategy_neighbours_[i] = perception_->neighbours(i);
      for (const Neighbour& nb : neighbours_[i]) {
        if (std::abs(bearing(poses[i], nb.position)) >= scene_.avoidance.alpha)
          strategy_neighbours_[i].push_back(nb);
      }
    }
  }
}

void Simulation::step() {
  using Clock = std::chrono::steady_clock;
  Clock::time_point mark = Clock::now();
  auto lap = [&mark](double& phase) {
    const Clock::time_point now = Clock::now();
    phase += std::chrono::duration<double>(now - mark).count();
    mark = now;
  };
  const std::size_t n = world_->robot_count();
  std::vector<Pose> poses;
  sense(poses);
  for (std::size_t i = 0; i < n; ++i) {
    record_.robots[i].pose = poses[i];
    record_.robots[i].e = team_.own_map(i).error();
    record_.robots[i].rear = &rear_[i];
  }
  lap(phases_.sense);

  // Control. The coverage pass evaluates law (11) against Q(t) and, visiting the same cells,
  // integrates Q over [t, t + dt] with the step's start footprint (rectangle rule).
  team_.step(poses, scene_.dt, threads_);
  lap(phases_.coverage);
  // Whether each footprint touches uncovered area: a turning agent resumes on it, an agent
  // whose footprint has long touched none is idle.
  std::vector<bool> touches(n, false), progressing(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t count = team_.uncovered_in_footprint(i);
    touches[i] = count > 0;
    progressing[i] = count < patch_uncovered_[i];
    patch_uncovered_[i] = count;
  }
  TeamView team;
  team.t = t_;
  team.dt = scene_.dt;
  team.poses = &poses;
  team.global = &team_.global_map();
  team.obstacles = &scene_.obstacles;
  team.touches = &touches;
  team.progressing = &progressing;
  active().begin_step(team);
  lap(phases_.supervisor);

  // Every output is checked before any robot acts: a failing controller leaves the world and
  // the record as the last step left them.
  decide(poses, team);
  record_.step = steps_ + 1;
  record_.t = t_;
  for (std::size_t i = 0; i < n; ++i) actuate(i, poses[i], outputs_[i]);
  lap(phases_.control);

  world_->step(scene_.dt);
  ++steps_;
  t_ = static_cast<double>(steps_) * scene_.dt;
  lap(phases_.world);
  measure();
  finish_record();
  lap(phases_.measure);
}

std::optional<double> Simulation::distance_to_edge(const Ray& ray) const {
  const Domain& d = scene_.domain;
  const Eigen::Vector2d& o = ray.origin;
  if (o.x() < d.xmin || o.x() > d.xmax || o.y() < d.ymin || o.y() > d.ymax) return 0.0;
  double s = ray.max_range;
  const Eigen::Vector2d& v = ray.direction;
  if (v.x() > 0.0) s = std::min(s, (d.xmax - o.x()) / v.x());
  if (v.x() < 0.0) s = std::min(s, (d.xmin - o.x()) / v.x());
  if (v.y() > 0.0) s = std::min(s, (d.ymax - o.y()) / v.y());
  if (v.y() < 0.0) s = std::min(s, (d.ymin - o.y()) / v.y());
  if (s >= ray.max_range) return std::nullopt;
  return s;
}

void Simulation::drive(std::shared_ptr<ExternalController> c, std::vector<std::size_t> robots) {
  const std::size_t n = world_->robot_count();
  std::vector<bool> named(n, false);
  for (std::size_t i : robots) {
    if (i >= n)
      throw std::invalid_argument("robot " + std::to_string(i) + " does not exist: the scene has " +
                                  std::to_string(n) + " robots (0 to " + std::to_string(n - 1) +
                                  ")");
    if (named[i])
      throw std::invalid_argument("robot " + std::to_string(i) +
                                  " is named twice: each robot is driven by one controller");
    named[i] = true;
  }
  if (!c) {
    driven_.reset();
    return;
  }
  std::vector<bool> drives(n, robots.empty());
  for (std::size_t i : robots) drives[i] = true;
  driven_ = std::make_unique<ExternallyDriven>(*controller_, std::move(c), std::move(drives));
}

void Simulation::decide(const std::vector<Pose>& poses, const TeamView& team) {
  const std::size_t n = poses.size();
  const std::int64_t step = steps_ + 1;
  auto where = [&](std::size_t i) {
    return "robot " + std::to_string(i) + " at step " + std::to_string(step) +
           " (t = " + format_double(t_) + " s)";
  };
  views_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    RobotView& v = views_[i];
    v.id = i;
    v.t = t_;
    v.dt = scene_.dt;
    v.pose = poses[i];
    v.own_map = &team_.own_map(i);
    v.sums = &team_.sums(i);
    v.footprint = &team_.patch(i);
    v.neighbours = perception_ ? &strategy_neighbours_[i] : &neighbours_[i];
    v.rear = &rear_[i];
  }
  Controller& c = active();
  try {
    c.command_all(team, views_, outputs_);
  } catch (const RobotCommandError& e) {
    throw ControllerError(
        "controller " + c.name() + " failed for " + where(e.robot) + ": " + e.what(), e.robot,
        step);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Command& cmd = outputs_[i].cmd;
    if (!finite(cmd)) {
      throw ControllerError(
          std::string("controller ") + (driven_ && driven_->drives(i) ? "external" : c.name()) +
              " asked a non-finite command of " + where(i) + ": u = " + format_double(cmd.u) +
              ", omega = " + format_double(cmd.omega),
          i, step);
    }
  }
}

void Simulation::actuate(std::size_t i, const Pose& q, const ControlOutput& out) {
  // The robot's row of the step record is the one place a step's data goes: what the
  // controller asked, every rule that changed it, what the world was given.
  RobotStep& r = record_.robots[i];
  const Command previous = r.cmd;
  r.mode = out.mode;
  r.strategy = out.strategy;
  r.label = out.label;
  r.law = out.law.value_or(out.cmd);
  r.obstacle_bound = out.obstacle_bound;
  r.rear_refused = out.rear_refused;
  r.excursion = excursion(scene_.domain, q);
  waypoints_[i] = out.waypoint;
  if (out.returning) ++counters_.returns;
  if (out.rear_refused || out.strategy == StrategyCase::rear_blocked) ++counters_.rear_blocks;
  if (out.strategy == StrategyCase::avoid || out.strategy == StrategyCase::avoid_ahead)
    ++counters_.avoid_steps;
  Command c = out.cmd;
  r.wanted = c;
  r.limited = false;
  r.safety_modified = false;
  r.deadlock = false;
  if (scene_.mode == ControlMode::safe) {
    const SafetyParams& sp = scene_.safety;
    r.deadlock = escaping(deadlock_[i], t_);
    SafetyInput in;
    in.q = q;
    in.nominal = c;
    in.previous = previous;
    in.dt = scene_.dt;
    in.body_radius = scene_.profile.body_radius;
    in.arena = scene_.domain;
    in.u_max = scene_.limits.u_max;
    in.omega_max = scene_.limits.omega_max;
    in.escape = r.deadlock;
    in.escape_angle = escape_angle(sp, deadlock_[i]);
    const SafetyResult f = safety_filter(sp, scene_.profile, in, neighbours_[i]);
    c = f.cmd;
    r.safety_modified = f.modified;
    if (f.modified) ++counters_.safety_interventions;
    if (f.capped) ++counters_.safety_capped;
    if (!f.feasible) {
      ++counters_.safety_infeasible;
      counters_.infeasible_robot += f.infeasible_robot ? 1 : 0;
      counters_.infeasible_obstacle += f.infeasible_obstacle ? 1 : 0;
      counters_.infeasible_arena += f.infeasible_arena ? 1 : 0;
    }
    if (update_deadlock(sp, deadlock_[i], f, r.wanted, t_, scene_.dt)) ++counters_.deadlocks;
  } else {
    const Command asked = c;
    if (scene_.limits.u_max) c.u = clamp_abs(c.u, *scene_.limits.u_max, counters_.u_limit_binds);
    if (scene_.limits.omega_max)
      c.omega = clamp_abs(c.omega, *scene_.limits.omega_max, counters_.omega_limit_binds);
    r.limited = c.u != asked.u || c.omega != asked.omega;
  }
  // The profile's drive last: in safe mode the filter already kept its limits, so this binds
  // only by rounding; in paper mode it is what the robot can do with the paper's command.
  const DriveCommand drive = drive_command(scene_.profile, previous, c, scene_.dt);
  r.drive_limited = drive.speed_bound || drive.accel_bound;
  if (drive.speed_bound) ++counters_.speed_binds;
  if (drive.accel_bound) ++counters_.accel_binds;
  r.cmd = drive.cmd;
  counters_.max_abs_u = std::max(counters_.max_abs_u, std::abs(r.cmd.u));
  counters_.control_energy += (r.cmd.u * r.cmd.u + r.cmd.omega * r.cmd.omega) * scene_.dt;
  world_->set_command(i, r.cmd);
}

void Simulation::finish_record() {
  const std::size_t n = world_->robot_count();
  record_.t_end = t_;
  if (steps_ == 0) record_.t = t_;
  record_.poses.resize(n);
  record_.e.resize(n);
  record_.waypoints.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    record_.poses[i] = world_->pose(i);
    record_.e[i] = team_.own_map(i).error();
    record_.waypoints[i] = waypoints_[i];
  }
  record_.E = team_.global_map().uncovered_fraction();
  record_.metrics = metrics_;
  record_.contacts = &contacts_;
  record_.team = &team_;
  record_.supervisor = controller_->supervisor();
  record_.totals = &counters_;
}

void Simulation::measure() {
  const std::size_t n = world_->robot_count();
  // One key per (robot, body): bodies are robots, then obstacles, then the walls.
  const std::uint64_t bodies = n + scene_.obstacles.size() + kWalls;
  auto key = [&](std::size_t robot, std::uint64_t body) { return robot * bodies + body; };
  const double r = scene_.avoidance.r;
  metrics_.min_pair_distance = std::numeric_limits<double>::infinity();
  metrics_.min_obstacle_clearance = std::numeric_limits<double>::infinity();
  // A pair below r now that was not at the last step is a violation's onset.
  below_r_now_.clear();
  positions_.resize(n);
  for (std::size_t i = 0; i < n; ++i) positions_[i] = world_->pose(i).position();
  if (steps_ > 0) {
    for (std::size_t i = 0; i < n; ++i) counters_.distance += (positions_[i] - previous_[i]).norm();
  }
  previous_ = positions_;
  grid_.build(positions_);  // once a step: sense() of the next step uses it too
  // Pairs nearer than the grid's radius come from the grid; only when there is none is the
  // closest pair farther, and then all pairs are scanned (sparse teams only).
  for (std::size_t i = 0; i < n; ++i) {
    grid_.neighbours(i, near_);
    for (std::size_t j : near_) {
      if (j <= i) continue;
      const double d = (positions_[i] - positions_[j]).norm();
      metrics_.min_pair_distance = std::min(metrics_.min_pair_distance, d);
      if (d < r) below_r_now_.push_back(key(i, j));
    }
  }
  if (!std::isfinite(metrics_.min_pair_distance)) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        metrics_.min_pair_distance =
            std::min(metrics_.min_pair_distance, (positions_[i] - positions_[j]).norm());
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& pi = positions_[i];
    metrics_.min_obstacle_clearance =
        std::min(metrics_.min_obstacle_clearance, obstacle_grid_.nearest_surface(pi));
    obstacle_grid_.near(pi, r, near_obstacles_);
    for (std::size_t o : near_obstacles_) {
      const double c = (pi - scene_.obstacles[o].centre).norm() - scene_.obstacles[o].radius;
      if (c < r) below_r_now_.push_back(key(i, n + o));
    }
  }
  std::sort(below_r_now_.begin(), below_r_now_.end());
  for (std::uint64_t k : below_r_now_) {
    if (!std::binary_search(below_r_.begin(), below_r_.end(), k)) ++counters_.violations;
  }
  below_r_.swap(below_r_now_);
  // Time outside D: the steps that end with the centre outside count in full.
  for (std::size_t i = 0; i < n; ++i) {
    const double x = excursion(scene_.domain, world_->pose(i));
    counters_.max_excursion = std::max(counters_.max_excursion, x);
    if (x > 0.0 && steps_ > 0) counters_.time_outside += scene_.dt;
  }
  counters_.min_pair_distance = std::min(counters_.min_pair_distance, metrics_.min_pair_distance);
  counters_.min_obstacle_clearance =
      std::min(counters_.min_obstacle_clearance, metrics_.min_obstacle_clearance);

  contacts_ = world_->contacts();
  metrics_.contacts = static_cast<int>(contacts_.size());
  auto body = [&](HitKind kind, int id) {
    const auto k = static_cast<std::uint64_t>(id);
    return kind == HitKind::robot      ? k
           : kind == HitKind::obstacle ? n + k
                                       : n + scene_.obstacles.size() + k;
  };
  touching_now_.clear();
  for (const Contact& c : contacts_) {
    const bool a_is_robot = c.kind_a == HitKind::robot;
    if (!a_is_robot && c.kind_b != HitKind::robot) continue;  // worlds report robot contacts only
    const std::size_t robot = static_cast<std::size_t>(a_is_robot ? c.a : c.b);
    const std::uint64_t other = a_is_robot ? body(c.kind_b, c.b) : body(c.kind_a, c.a);
    if (robot >= n || other >= bodies) continue;
    const std::uint64_t slot = key(robot, other);
    if (!std::binary_search(touching_.begin(), touching_.end(), slot)) {
      ++counters_.contact_onsets;
      const HitKind other_kind = a_is_robot ? c.kind_b : c.kind_a;
      if (other_kind == HitKind::robot) ++counters_.robot_contacts;
      if (other_kind == HitKind::obstacle) ++counters_.obstacle_contacts;
      if (other_kind == HitKind::wall) ++counters_.wall_contacts;
    }
    touching_now_.push_back(slot);
  }
  std::sort(touching_now_.begin(), touching_now_.end());
  touching_.swap(touching_now_);
}

}  // namespace covsim
