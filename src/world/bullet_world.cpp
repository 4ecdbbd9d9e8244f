// The Bullet world. Choices, each the simplest stable one:
//
// - Planar motion without a ground: gravity is zero and there is no ground body; robots are
//   dynamic bodies held at a fixed height (1 mm above z = 0) by a linear factor (1, 1, 0) and
//   kept upright by an angular factor (0, 0, 1). Nothing can tilt or fall, so no ground
//   friction or suspension is modelled: the unicycle command is the robot's motion, and the
//   bodies' only physical interaction is through contacts with each other, obstacles, walls.
// - An ideal robot's unicycle is imposed: before every fixed substep (stepSimulation(h, 0),
//   exactly one step of h) its linear velocity is set to (u cos yaw, u sin yaw, 0) and its
//   angular velocity to (0, 0, omega), yaw being the current yaw plus omega h / 2 (the
//   mid-substep heading); the contact solver then removes whatever would push into another
//   body. Velocity is the step's displacement over dt.
// - A driven robot (RobotDrive) gets, before every substep, the force along its heading, the
//   force across it and the yaw torque that would bring its velocity to the command within the
//   substep, each clipped: along the heading to the motors' peak force or the wheels'
//   traction, whichever is lower, across it to the traction (no gravity is simulated, so
//   traction is mu m g with g = 9.81 m/s^2), the torque to the motors' peak. Free of contacts the
//   chassis follows its command within a substep or two; in contact it pushes and is pushed back
//   through the same bounded forces.
// - Robot shape: the convex hull of the chassis mesh, scaled so that its largest distance from
//   the z axis is body.radius and translated so that it stands on its own z = 0. Bullet
//   inflates convex hulls by a collision margin; the hull's points are pulled in by that
//   margin so that the inflated hull keeps the radius and height asked for.
// - Contacts rest at a small penetration (kLinearSlop): the solver lets a pushing body sink
//   that far and no farther, so a robot pressing against something reports a contact of
//   about that depth, steadily, instead of one that flickers around distance zero.
// - Ray casts run in one horizontal plane, the sensor height: half way up the robot hull,
//   lowered to half the lowest obstacle or wall if one is lower, so that every ray meets
//   robots, obstacles and walls where their sides are vertical. Bullet's broadphase finds the
//   bodies a ray may meet; each is then intersected exactly (see cast_rays).
// - Bullet is single precision here (see bullet_convert.hpp): poses carry float rounding,
//   ~1e-6 m per substep at 10-50 m from the origin; everything outside Bullet is double.
#include "covsim/world/bullet_world.hpp"

#include <LinearMath/btConvexHullComputer.h>
#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "covsim/core/robot_profile.hpp"  // kGravity, for the wheels' traction only
#include "covsim/world/bullet_convert.hpp"

namespace covsim {

namespace {

constexpr double kLift = 0.001;         ///< m, robots' body origin above the ground plane
constexpr double kHullMargin = 0.01;    ///< m, Bullet collision margin of the robot hull
constexpr double kLinearSlop = 0.002;   ///< m, resting penetration the contact solver allows
constexpr double kWallThickness = 0.2;  ///< m

// Which of our bodies a btCollisionObject is: user index = HitKind, user index 2 = id.
void tag(btCollisionObject& o, HitKind kind, int id) {
  o.setUserIndex(static_cast<int>(kind));
  o.setUserIndex2(id);
}
HitKind kind_of(const btCollisionObject& o) { return static_cast<HitKind>(o.getUserIndex()); }

// Every body whose broadphase bounds the ray crosses, but one (the caster).
struct Candidates final : btBroadphaseRayCallback {
  Candidates(const btVector3& dir, btScalar length, const btCollisionObject* skip) : skip_(skip) {
    // The cached ray data btDbvtBroadphase::rayTest expects (as btCollisionWorld sets it);
    // dir is a unit vector.
    for (int a = 0; a < 3; ++a) {
      m_rayDirectionInverse[a] =
          dir[a] == btScalar(0) ? btScalar(BT_LARGE_FLOAT) : btScalar(1) / dir[a];
      m_signs[a] = m_rayDirectionInverse[a] < 0 ? 1u : 0u;
    }
    m_lambda_max = length;
  }
  bool process(const btBroadphaseProxy* proxy) override {
    const auto* o = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    if (o != skip_) hits.push_back(o);
    return true;
  }
  const btCollisionObject* skip_;
  std::vector<const btCollisionObject*> hits;
};

// Exact ray intersections in the sensor plane, in double: the distance along a unit ray at
// which it enters a shape, 0 from inside, none if it misses within max_range.
std::optional<double> ray_circle(const Eigen::Vector2d& o, const Eigen::Vector2d& d,
                                 double max_range, const Eigen::Vector2d& c, double r) {
  const Eigen::Vector2d oc = o - c;
  const double cc = oc.squaredNorm() - r * r;
  if (cc <= 0.0) return 0.0;
  const double b = oc.dot(d);
  if (b >= 0.0) return std::nullopt;
  const double disc = b * b - cc;
  if (disc < 0.0) return std::nullopt;
  const double s = -b - std::sqrt(disc);
  if (s > max_range) return std::nullopt;
  return s;
}

// A convex region {p : n_k . p <= h_k for all k} (Cyrus-Beck clipping).
struct HalfSpace {
  Eigen::Vector3d n;
  double h;
};
std::optional<double> ray_convex(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                 double max_range, const std::vector<HalfSpace>& planes) {
  double enter = 0.0;
  double leave = max_range;
  for (const HalfSpace& p : planes) {
    const double along = p.n.dot(d);
    const double room = p.h - p.n.dot(o);  // >= 0: the origin is on the inner side
    if (std::abs(along) < 1e-12) {
      if (room < 0.0) return std::nullopt;  // parallel and outside
      continue;
    }
    const double s = room / along;
    if (along < 0.0) {
      enter = std::max(enter, s);
    } else {
      leave = std::min(leave, s);
    }
    if (enter > leave) return std::nullopt;
  }
  return enter;
}

std::vector<HalfSpace> box_planes(const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  std::vector<HalfSpace> out;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d n = Eigen::Vector3d::Unit(a);
    out.push_back({n, centre[a] + half[a]});
    out.push_back({-n, -(centre[a] - half[a])});
  }
  return out;
}

}  // namespace

struct BulletWorld::Impl {
  // Declaration order is construction order; destruction runs backwards, bodies first (after
  // ~Impl has taken them out of the world), the dynamics world before what it was built on.
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> robots;
  std::vector<std::unique_ptr<btRigidBody>> statics;  // obstacles, then walls

  // The same geometry in double for exact ray casts: the robot hull in its body frame
  // (margin included), the obstacles' circles, the walls' boxes.
  std::vector<HalfSpace> hull_planes;
  std::vector<Obstacle> obstacles;
  std::vector<std::vector<HalfSpace>> walls;

  std::vector<Command> commands;
  std::vector<Eigen::Vector2d> velocity;
  std::optional<RobotDrive> drive;
  double mass = 1.0;
  double substep_hz = 240.0;
  double sensor_z = 0.15;

  ~Impl() {
    if (!world) return;
    for (auto it = statics.rbegin(); it != statics.rend(); ++it) world->removeRigidBody(it->get());
    for (auto it = robots.rbegin(); it != robots.rend(); ++it) world->removeRigidBody(it->get());
  }

  void add_static(std::unique_ptr<btCollisionShape> shape, const Eigen::Vector3d& centre,
                  HitKind kind, int id) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(bt::to_bt(centre));
    btRigidBody::btRigidBodyConstructionInfo info(0.0f, nullptr, shape.get());
    info.m_startWorldTransform = t;
    info.m_friction = 0.5f;
    info.m_restitution = 0.0f;
    auto body = std::make_unique<btRigidBody>(info);
    tag(*body, kind, id);
    shapes.push_back(std::move(shape));
    statics.push_back(std::move(body));
    world->addRigidBody(statics.back().get());
  }

  // The driven chassis' forces for one substep of h seconds (see the notes at the top).
  void push(btRigidBody& rb, const Command& c, double h) const {
    const RobotDrive& d = *drive;
    const double yaw = bt::yaw(rb.getWorldTransform().getBasis());
    const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw));
    const Eigen::Vector2d across(-along.y(), along.x());
    const Eigen::Vector2d v = bt::to_eigen2(rb.getLinearVelocity());
    const double w = static_cast<double>(rb.getAngularVelocity().z());
    const double inertia = 1.0 / static_cast<double>(rb.getInvInertiaTensorWorld()[2][2]);
    const double traction = d.traction * mass * kGravity;
    // The motors push through the tyres: no harder along the heading than they grip.
    const double peak_force = std::min(d.peak * mass * d.max_linear_acceleration, traction);
    const double peak_torque = d.peak * inertia * d.max_angular_acceleration;
    const double f_along = std::clamp(mass * (c.u - v.dot(along)) / h, -peak_force, peak_force);
    const double f_across = std::clamp(-mass * v.dot(across) / h, -traction, traction);
    const double torque = std::clamp(inertia * (c.omega - w) / h, -peak_torque, peak_torque);
    const Eigen::Vector2d f = f_along * along + f_across * across;
    rb.applyCentralForce(btVector3(bt::scalar(f.x()), bt::scalar(f.y()), 0));
    rb.applyTorque(btVector3(0, 0, bt::scalar(torque)));
  }

  // Where a ray (in the sensor plane) first meets one body.
  std::optional<double> intersect(const btCollisionObject& o, const Ray& ray) const {
    const int id = o.getUserIndex2();
    switch (kind_of(o)) {
      case HitKind::robot: {
        // Into the body frame. The body's rotation is a pure yaw (angular factor (0, 0, 1)),
        // so its planar pose and height are its whole transform.
        const btTransform& t = o.getWorldTransform();
        const Pose q = bt::to_pose(t);
        const double c = std::cos(q.theta), s = std::sin(q.theta);
        const Eigen::Vector2d rel = ray.origin - q.position();
        const Eigen::Vector3d ob(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y(),
                                 sensor_z - static_cast<double>(t.getOrigin().z()));
        const Eigen::Vector3d db(c * ray.direction.x() + s * ray.direction.y(),
                                 -s * ray.direction.x() + c * ray.direction.y(), 0.0);
        return ray_convex(ob, db, ray.max_range, hull_planes);
      }
      case HitKind::obstacle: {
        const Obstacle& ob = obstacles[static_cast<std::size_t>(id)];
        return ray_circle(ray.origin, ray.direction, ray.max_range, ob.centre, ob.radius);
      }
      case HitKind::wall: {
        const Eigen::Vector3d o3(ray.origin.x(), ray.origin.y(), sensor_z);
        const Eigen::Vector3d d3(ray.direction.x(), ray.direction.y(), 0.0);
        return ray_convex(o3, d3, ray.max_range, walls[static_cast<std::size_t>(id)]);
      }
      case HitKind::none:
        break;
    }
    return std::nullopt;
  }
};

namespace {

struct Hull {
  std::unique_ptr<btConvexHullShape> shape;
  std::vector<HalfSpace> planes;  // of the shape with its margin, body frame
  double height = 0.0;
};

// The chassis hull: scaled so that the largest planar radius is `radius`, standing on z = 0,
// its points pulled in by the collision margin Bullet adds back on every side.
Hull make_hull(const RobotBody& body) {
  if (body.chassis.vertices.empty())
    throw std::invalid_argument("BulletWorld: the robot chassis mesh has no vertices");
  if (!(body.radius > 0.0))
    throw std::invalid_argument("BulletWorld: the robot radius must be positive");
  double rmax = 0.0;
  double zmin = std::numeric_limits<double>::infinity();
  double zmax = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3f& v : body.chassis.vertices) {
    const Eigen::Vector3d p = v.cast<double>();
    rmax = std::max(rmax, std::hypot(p.x(), p.y()));
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
  }
  if (!(rmax > 0.0) || !(zmax > zmin)) {
    throw std::invalid_argument(
        "BulletWorld: the robot chassis mesh is flat (no planar extent or no height)");
  }
  const double s = body.radius / rmax;
  Hull out;
  out.height = s * (zmax - zmin);
  const double margin = std::min({kHullMargin, 0.25 * body.radius, 0.25 * out.height});
  const double planar = s * (body.radius - margin) / body.radius;
  const double vertical = s * (out.height - 2.0 * margin) / out.height;
  std::vector<double> coords;
  coords.reserve(3 * body.chassis.vertices.size());
  for (const Eigen::Vector3f& v : body.chassis.vertices) {
    coords.push_back(planar * static_cast<double>(v.x()));
    coords.push_back(planar * static_cast<double>(v.y()));
    coords.push_back(margin + vertical * (static_cast<double>(v.z()) - zmin));
  }
  btConvexHullComputer hull;
  hull.compute(coords.data(), static_cast<int>(3 * sizeof(double)),
               static_cast<int>(body.chassis.vertices.size()), 0, 0);
  if (hull.vertices.size() < 4 || hull.faces.size() < 4) {
    throw std::invalid_argument("BulletWorld: the robot chassis mesh has no volume");
  }
  out.shape = std::make_unique<btConvexHullShape>();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int k = 0; k < hull.vertices.size(); ++k) {
    out.shape->addPoint(hull.vertices[k], false);
    centroid += bt::to_eigen3(hull.vertices[k]);
  }
  centroid /= static_cast<double>(hull.vertices.size());
  out.shape->setMargin(bt::scalar(margin));
  out.shape->recalcLocalAabb();
  // One half-space per face (Newell normal), pushed out by the margin: the shape Bullet
  // collides is the hull grown by a ball of that radius, which this matches on the faces and
  // exceeds at the edges by at most margin * (1 / cos(half the edge's turn) - 1).
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    std::vector<Eigen::Vector3d> poly;
    const btConvexHullComputer::Edge* e = first;
    do {
      poly.push_back(bt::to_eigen3(hull.vertices[e->getSourceVertex()]));
      e = e->getNextEdgeOfFace();
    } while (e != first && poly.size() <= static_cast<std::size_t>(hull.vertices.size()));
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < poly.size(); ++k) n += poly[k].cross(poly[(k + 1) % poly.size()]);
    if (!(n.norm() > 1e-12)) continue;
    n.normalize();
    double h = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : poly) h = std::max(h, n.dot(p));
    if (n.dot(centroid) > h) {  // the centroid lies inside: flip a face wound the other way
      n = -n;
      h = -std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& p : poly) h = std::max(h, n.dot(p));
    }
    out.planes.push_back({n, h + margin});
  }
  return out;
}

}  // namespace

BulletWorld::BulletWorld(const std::vector<Pose>& poses, const RobotBody& body,
                         const std::vector<Obstacle>& obstacles, const BulletConfig& config)
    : impl_(std::make_unique<Impl>()) {
  if (!(config.substep_hz > 0.0))
    throw std::invalid_argument("BulletWorld: substep_hz must be positive");
  if (!(body.mass > 0.0))
    throw std::invalid_argument("BulletWorld: the robot mass must be positive");
  Impl& m = *impl_;
  m.substep_hz = config.substep_hz;
  m.collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  m.dispatcher = std::make_unique<btCollisionDispatcher>(m.collision_config.get());
  m.broadphase = std::make_unique<btDbvtBroadphase>();
  m.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  m.world = std::make_unique<btDiscreteDynamicsWorld>(m.dispatcher.get(), m.broadphase.get(),
                                                      m.solver.get(), m.collision_config.get());
  m.world->setGravity(btVector3(0, 0, 0));
  m.world->getSolverInfo().m_linearSlop = bt::scalar(kLinearSlop);

  Hull hull = make_hull(body);
  m.hull_planes = std::move(hull.planes);
  // Sensor height: mid-hull, and low enough to meet every obstacle and wall.
  m.sensor_z = kLift + 0.5 * hull.height;
  for (const Obstacle& o : obstacles) m.sensor_z = std::min(m.sensor_z, 0.5 * o.height);
  if (config.walls) m.sensor_z = std::min(m.sensor_z, 0.5 * config.wall_height);

  // Robots: one shared hull, one motion state and body each.
  btVector3 inertia(0, 0, 0);
  hull.shape->calculateLocalInertia(bt::scalar(body.mass), inertia);
  btConvexHullShape* robot_shape = hull.shape.get();
  m.shapes.push_back(std::move(hull.shape));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    auto state = std::make_unique<btDefaultMotionState>(bt::to_bt(poses[i], kLift));
    btRigidBody::btRigidBodyConstructionInfo info(bt::scalar(body.mass), state.get(), robot_shape,
                                                  inertia);
    info.m_friction = bt::scalar(body.friction);
    info.m_restitution = 0.0f;
    auto rb = std::make_unique<btRigidBody>(info);
    rb->setLinearFactor(btVector3(1, 1, 0));
    rb->setAngularFactor(btVector3(0, 0, 1));
    rb->setActivationState(DISABLE_DEACTIVATION);
    tag(*rb, HitKind::robot, static_cast<int>(i));
    m.motion_states.push_back(std::move(state));
    m.robots.push_back(std::move(rb));
    m.world->addRigidBody(m.robots.back().get());
  }
  m.commands.assign(poses.size(), Command{});
  m.drive = body.drive;
  m.mass = body.mass;
  m.velocity.assign(poses.size(), Eigen::Vector2d::Zero());

  // Obstacles: static z-up cylinders standing on the ground.
  m.obstacles = obstacles;
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const Obstacle& o = obstacles[j];
    if (!(o.radius > 0.0) || !(o.height > 0.0)) {
      throw std::invalid_argument("BulletWorld: obstacle " + std::to_string(j) +
                                  " needs a positive radius and height");
    }
    auto shape = std::make_unique<btCylinderShapeZ>(
        btVector3(bt::scalar(o.radius), bt::scalar(o.radius), bt::scalar(0.5 * o.height)));
    m.add_static(std::move(shape), Eigen::Vector3d(o.centre.x(), o.centre.y(), 0.5 * o.height),
                 HitKind::obstacle, static_cast<int>(j));
  }

  // Walls: four boxes just outside D, overlapping at the corners. Ids: 0 x-min, 1 x-max,
  // 2 y-min, 3 y-max.
  if (config.walls) {
    const Domain& d = config.domain;
    if (!(d.width() > 0.0) || !(d.height() > 0.0) || !(config.wall_height > 0.0)) {
      throw std::invalid_argument(
          "BulletWorld: walls need a domain and a wall height that are not empty");
    }
    const double t = kWallThickness;
    const double hz = 0.5 * config.wall_height;
    const double cx = 0.5 * (d.xmin + d.xmax);
    const double cy = 0.5 * (d.ymin + d.ymax);
    const Eigen::Vector3d x_half(0.5 * t, 0.5 * d.height() + t, hz);
    const Eigen::Vector3d y_half(0.5 * d.width() + t, 0.5 * t, hz);
    struct Box {
      Eigen::Vector3d centre, half;
    };
    const Box boxes[4] = {
        {Eigen::Vector3d(d.xmin - 0.5 * t, cy, hz), x_half},
        {Eigen::Vector3d(d.xmax + 0.5 * t, cy, hz), x_half},
        {Eigen::Vector3d(cx, d.ymin - 0.5 * t, hz), y_half},
        {Eigen::Vector3d(cx, d.ymax + 0.5 * t, hz), y_half},
    };
    for (int w = 0; w < 4; ++w) {
      m.add_static(std::make_unique<btBoxShape>(bt::to_bt(boxes[w].half)), boxes[w].centre,
                   HitKind::wall, w);
      m.walls.push_back(box_planes(boxes[w].centre, boxes[w].half));
    }
  }
  m.world->updateAabbs();
}

BulletWorld::~BulletWorld() = default;

std::size_t BulletWorld::robot_count() const { return impl_->robots.size(); }

Pose BulletWorld::pose(std::size_t robot) const {
  return bt::to_pose(impl_->robots[robot]->getWorldTransform());
}

Eigen::Vector2d BulletWorld::velocity(std::size_t robot) const { return impl_->velocity[robot]; }

void BulletWorld::set_command(std::size_t robot, const Command& c) { impl_->commands[robot] = c; }

void BulletWorld::step(double dt) {
  Impl& m = *impl_;
  if (!(dt > 0.0)) return;
  // At least substep_hz: dt = 0.01 s at 240 Hz takes 3 substeps (300 Hz), not 2.
  const long n = std::max(1L, static_cast<long>(std::ceil(dt * m.substep_hz - 1e-9)));
  const btScalar h = bt::scalar(dt / static_cast<double>(n));
  const std::size_t count = m.robots.size();
  std::vector<Eigen::Vector2d> start(count);
  for (std::size_t i = 0; i < count; ++i)
    start[i] = bt::to_eigen2(m.robots[i]->getWorldTransform().getOrigin());
  for (long k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < count; ++i) {
      btRigidBody& rb = *m.robots[i];
      const Command& c = m.commands[i];
      if (m.drive) {
        m.push(rb, c, static_cast<double>(h));
        continue;
      }
      // The heading half way through the substep: the direction of the exact arc's chord, so
      // that free motion matches the exact unicycle to float rounding (from the substep's
      // starting yaw it would lag by omega h / 2, a drift of ~u h / 2 in position).
      const double yaw =
          bt::yaw(rb.getWorldTransform().getBasis()) + 0.5 * c.omega * static_cast<double>(h);
      rb.setLinearVelocity(
          btVector3(bt::scalar(c.u * std::cos(yaw)), bt::scalar(c.u * std::sin(yaw)), 0));
      rb.setAngularVelocity(btVector3(0, 0, bt::scalar(c.omega)));
    }
    m.world->stepSimulation(h, 0);  // maxSubSteps = 0: exactly one step of h
  }
  for (std::size_t i = 0; i < count; ++i) {
    m.velocity[i] = (bt::to_eigen2(m.robots[i]->getWorldTransform().getOrigin()) - start[i]) / dt;
  }
  // The broadphase bounds were last computed before the final substep's motion: bring them up
  // to date for the ray casts that follow.
  m.world->updateAabbs();
}

// Bullet finds the candidates (the broadphase tree's ray test: every body whose bounds the
// ray crosses, the ignored robot skipped); each is intersected exactly with the geometry it
// collides with, and the nearest wins. Bullet's own narrow-phase ray test (rayTest) was
// measured off by up to 1.6 mm (GJK cast) or 2-15 mm short (the default sub-simplex cast) on
// a 0.5 m cylinder, and misses a ray that starts inside a body; this is exact and reports 0
// from inside, like KinematicWorld.
void BulletWorld::cast_rays(const std::vector<Ray>& rays, std::vector<RayHit>& hits) const {
  const Impl& m = *impl_;
  hits.assign(rays.size(), RayHit{});
  for (std::size_t k = 0; k < rays.size(); ++k) {
    if (!(rays[k].max_range > 0.0) || !(rays[k].direction.squaredNorm() > 0.0)) continue;
    Ray ray = rays[k];
    ray.direction.normalize();  // ranges in metres whatever the direction's length
    const btVector3 from = bt::to_bt(ray.origin, m.sensor_z);
    const btVector3 to =
        bt::to_bt(Eigen::Vector2d(ray.origin + ray.direction * ray.max_range), m.sensor_z);
    const btCollisionObject* skip = nullptr;
    if (ray.ignore_robot >= 0 && static_cast<std::size_t>(ray.ignore_robot) < m.robots.size()) {
      skip = m.robots[static_cast<std::size_t>(ray.ignore_robot)].get();
    }
    Candidates candidates(bt::to_bt(ray.direction, 0.0), bt::scalar(ray.max_range), skip);
    m.broadphase->rayTest(from, to, candidates);
    RayHit& hit = hits[k];
    for (const btCollisionObject* o : candidates.hits) {
      const std::optional<double> s = m.intersect(*o, ray);
      const HitKind kind = kind_of(*o);
      const int id = o->getUserIndex2();
      // Nearest first; equal ranges go to the lower (kind, id), whatever order the tree gave.
      if (s &&
          (!hit.range || *s < *hit.range ||
           (*s == *hit.range && std::make_pair(kind, id) < std::make_pair(hit.kind, hit.id)))) {
        hit.range = s;
        hit.kind = kind;
        hit.id = id;
      }
    }
  }
}

std::vector<Contact> BulletWorld::contacts() const {
  const Impl& m = *impl_;
  // (kind_a, a, kind_b, b) -> depth; the robot (the lower robot id) first.
  std::map<std::tuple<int, int, int, int>, double> found;
  btDispatcher& dispatcher = *m.dispatcher;
  const int manifolds = dispatcher.getNumManifolds();
  for (int k = 0; k < manifolds; ++k) {
    const btPersistentManifold& pm = *dispatcher.getManifoldByIndexInternal(k);
    const btCollisionObject* oa = pm.getBody0();
    const btCollisionObject* ob = pm.getBody1();
    if (oa == nullptr || ob == nullptr) continue;
    // The manifold's points were measured before the last substep's motion: measure them
    // again at the bodies' current transforms (what refreshContactPoints does, read-only).
    const btTransform& ta = oa->getWorldTransform();
    const btTransform& tb = ob->getWorldTransform();
    double min_distance = std::numeric_limits<double>::infinity();
    for (int p = 0; p < pm.getNumContacts(); ++p) {
      const btManifoldPoint& cp = pm.getContactPoint(p);
      const btVector3 pa = ta(cp.m_localPointA);
      const btVector3 pb = tb(cp.m_localPointB);
      min_distance =
          std::min(min_distance, static_cast<double>((pa - pb).dot(cp.m_normalWorldOnB)));
    }
    if (!(min_distance < 0.0)) continue;
    std::pair<HitKind, int> a{kind_of(*oa), oa->getUserIndex2()};
    std::pair<HitKind, int> b{kind_of(*ob), ob->getUserIndex2()};
    if (a.first != HitKind::robot && b.first != HitKind::robot) continue;  // static pairs
    if (b < a) std::swap(a, b);  // HitKind::robot sorts first; two robots by id
    auto key =
        std::make_tuple(static_cast<int>(a.first), a.second, static_cast<int>(b.first), b.second);
    auto [it, inserted] = found.emplace(key, -min_distance);
    if (!inserted) it->second = std::max(it->second, -min_distance);
  }
  std::vector<Contact> out;
  out.reserve(found.size());
  for (const auto& [key, depth] : found) {
    out.push_back({static_cast<HitKind>(std::get<0>(key)), std::get<1>(key),
                   static_cast<HitKind>(std::get<2>(key)), std::get<3>(key), depth});
  }
  return out;
}

}  // namespace covsim
