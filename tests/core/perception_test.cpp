// Camera perception on synthetic depth and id images: vertical cylinders ray-cast exactly at
// each pixel centre through the pinhole model, so that the estimates' errors are the
// method's own (pixel sampling), not a renderer's.
#include "covsim/core/perception.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace covsim {
namespace {

constexpr double kAlpha = kPi / 6.0;
constexpr double kBody = 0.4;

struct Cylinder {
  Eigen::Vector2d centre;
  double radius;
  double zlo, zhi;
  std::uint32_t id;
};

// The nearest hit along the ray o + t d (t > 0) of a vertical cylinder's side or top cap.
std::optional<double> hit(const Cylinder& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d oc = o.head<2>() - c.centre;
  const Eigen::Vector2d dp = d.head<2>();
  const double a = dp.squaredNorm(), b = 2.0 * oc.dot(dp),
               cc = oc.squaredNorm() - c.radius * c.radius;
  const double disc = b * b - 4.0 * a * cc;
  if (a > 0.0 && disc >= 0.0) {
    const double t = (-b - std::sqrt(disc)) / (2.0 * a);
    const double z = o.z() + t * d.z();
    if (t > 0.0 && z >= c.zlo && z <= c.zhi) best = t;
  }
  if (d.z() != 0.0) {
    const double t = (c.zhi - o.z()) / d.z();
    if (t > 0.0 && (o.head<2>() + t * dp - c.centre).norm() <= c.radius) best = std::min(best, t);
  }
  if (std::isfinite(best)) return best;
  return std::nullopt;
}

struct View {
  DepthImage depth;
  IdImage ids;
  CameraSpec cam;
  CameraIntrinsics k;
};

// What the camera of a robot at `q` sees: the cylinders, and the ground (id 0) below the
// horizon; nothing (depth 0) above it.
View render(const Pose& q, const std::vector<Cylinder>& bodies, CameraSpec cam = {}) {
  View v;
  v.cam = cam;
  v.k = camera_intrinsics(cam, kAlpha, 100.0);
  v.depth = {v.k.width, v.k.height, {}};
  v.ids = {v.k.width, v.k.height, {}};
  v.depth.pixels.assign(v.depth.value_count(), 0.0f);
  v.ids.pixels.assign(v.ids.value_count(), 0);
  const CameraFrame f = camera_frame(q, cam);
  for (int row = 0; row < v.k.height; ++row) {
    for (int col = 0; col < v.k.width; ++col) {
      // Unit depth along the axis: t is the depth.
      const Eigen::Vector3d d = back_project(f, v.k, col, row, 1.0) - f.eye;
      double best = f.eye.z() / -d.z();
      std::uint32_t id = 0;
      if (!(d.z() < 0.0)) best = std::numeric_limits<double>::infinity();
      for (const Cylinder& c : bodies) {
        if (const auto t = hit(c, f.eye, d); t && *t < best) {
          best = *t;
          id = c.id;
        }
      }
      const std::size_t at = static_cast<std::size_t>(row * v.k.width + col);
      if (std::isfinite(best) && best < v.k.far_plane) {
        v.depth.pixels[at] = static_cast<float>(best);
        v.ids.pixels[at] = id;
      }
    }
  }
  return v;
}

constexpr std::size_t kRobots = 3;

Cylinder robot_body(std::size_t i, const Eigen::Vector2d& p) {
  return {p, kBody, 0.05, 0.30, robot_body_id(i)};
}
Cylinder obstacle_body(std::size_t k, const Eigen::Vector2d& p, double radius, double height) {
  return {p, radius, 0.0, height, obstacle_body_id(kRobots, k)};
}

PerceptionParams params() {
  PerceptionParams p;
  p.robots = kRobots;
  p.body_radius = kBody;
  return p;
}

Eigen::Vector2d polar(const Pose& q, double range, double bearing) {
  return q.position() +
         range * Eigen::Vector2d(std::cos(q.theta + bearing), std::sin(q.theta + bearing));
}

std::vector<Detection> detect(const Pose& q, const std::vector<Cylinder>& bodies,
                              std::size_t obstacles) {
  const View v = render(q, bodies);
  return detect_bodies(v.depth, v.ids, v.cam, v.k, q, 0, obstacles, params());
}

TEST(CameraFrame, BackProjectInvertsProject) {
  CameraSpec cam;
  cam.pitch = 0.2;
  const CameraIntrinsics k = camera_intrinsics(cam, kAlpha, 100.0);
  const CameraFrame f = camera_frame({1.0, -2.0, 0.7}, cam);
  const Eigen::Vector3d p(5.0, 1.5, 0.1);
  const Eigen::Vector3d uvz = project(f, k, p);
  EXPECT_GT(uvz.z(), 0.0);
  EXPECT_LT((back_project(f, k, uvz.x(), uvz.y(), uvz.z()) - p).norm(), 1e-9);
  // The optical axis through the principal point, at the mount.
  const Eigen::Vector3d ahead = f.eye + 3.0 * f.forward;
  EXPECT_NEAR(project(f, k, ahead).x(), k.cx, 1e-9);
  EXPECT_NEAR(project(f, k, ahead).y(), k.cy, 1e-9);
  EXPECT_NEAR(f.eye.x(), 1.0 + cam.mount_x * std::cos(0.7), 1e-12);
  EXPECT_NEAR(f.eye.z(), cam.mount_z, 1e-12);
  // A point to the robot's left lands left of centre, a lower one below.
  const Eigen::Vector3d left = ahead + 0.5 * Eigen::Vector3d(-std::sin(0.7), std::cos(0.7), 0.0);
  EXPECT_LT(project(f, k, left).x(), k.cx);
  EXPECT_GT(project(f, k, ahead - Eigen::Vector3d(0, 0, 0.3)).y(), k.cy);
}

TEST(DetectBodies, OneRobotAtKnownRangeAndBearing) {
  const Pose q{2.0, 3.0, 0.4};
  for (const double range : {2.0, 4.0, 6.0}) {
    for (const double b : {-0.35, 0.0, 0.25}) {
      const Eigen::Vector2d at = polar(q, range, b);
      const std::vector<Detection> d = detect(q, {robot_body(1, at)}, 0);
      ASSERT_EQ(d.size(), 1u) << range << " " << b;
      EXPECT_EQ(d[0].body, robot_body_id(1));
      EXPECT_EQ(d[0].index, 1);
      EXPECT_FALSE(d[0].is_obstacle);
      EXPECT_EQ(d[0].radius, 0.0);
      EXPECT_NEAR(d[0].range, range, 0.01) << range << " " << b;
      EXPECT_NEAR(d[0].bearing, b, 0.2 * kPi / 180.0) << range << " " << b;
      EXPECT_LT((d[0].position - at).norm(), 0.02);
      const Neighbour n = to_neighbour(d[0], Eigen::Vector2d(0.5, 0.0));
      EXPECT_EQ(n.id, 1);
      EXPECT_FALSE(n.is_obstacle);
      EXPECT_EQ(n.velocity, Eigen::Vector2d(0.5, 0.0));
    }
  }
}

TEST(DetectBodies, TwoRobotsEachWithItsOwnEstimate) {
  const Pose q{0.0, 0.0, 0.0};
  const Eigen::Vector2d a = polar(q, 3.0, 0.3), b = polar(q, 5.0, -0.2);
  const std::vector<Detection> d = detect(q, {robot_body(1, a), robot_body(2, b)}, 0);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].index, 1);
  EXPECT_EQ(d[1].index, 2);
  EXPECT_LT((d[0].position - a).norm(), 0.02);
  EXPECT_LT((d[1].position - b).norm(), 0.02);
  // The nearer one fills more of the image.
  EXPECT_GT(d[0].pixels, d[1].pixels);
}

TEST(DetectBodies, RobotHiddenBehindAnObstacleIsNotDetected) {
  const Pose q{0.0, 0.0, 0.0};
  const std::vector<Detection> d =
      detect(q, {obstacle_body(0, {3.0, 0.0}, 1.0, 1.0), robot_body(1, {5.5, 0.1})}, 1);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_TRUE(d[0].is_obstacle);
  EXPECT_EQ(d[0].index, 0);
  // Half hidden (its left half shows beside the obstacle): seen, and its estimate is off the
  // true centre by less than its radius.
  const std::vector<Detection> half =
      detect(q, {obstacle_body(0, {3.0, -0.6}, 0.6, 1.0), robot_body(1, {5.5, 0.0})}, 1);
  ASSERT_EQ(half.size(), 2u);
  EXPECT_FALSE(half[0].is_obstacle);
  EXPECT_LT(half[0].pixels, d[0].pixels);
  EXPECT_LT((half[0].position - Eigen::Vector2d(5.5, 0.0)).norm(), kBody);
}

TEST(DetectBodies, ObstacleCentreAndRadiusFromTheCircleFit) {
  const Pose q{1.0, 1.0, 0.0};
  struct Case {
    double range, bearing, radius, height;
  };
  for (const Case& c : {Case{4.0, 0.1, 1.0, 1.0}, Case{6.0, -0.3, 0.5, 0.8},
                        Case{7.0, 0.0, 2.0, 1.5}, Case{2.5, 0.2, 0.3, 0.2}}) {
    const Eigen::Vector2d at = polar(q, c.range, c.bearing);
    const std::vector<Detection> d = detect(q, {obstacle_body(0, at, c.radius, c.height)}, 1);
    ASSERT_EQ(d.size(), 1u);
    EXPECT_TRUE(d[0].is_obstacle);
    EXPECT_EQ(d[0].body, obstacle_body_id(kRobots, 0));
    EXPECT_NEAR(d[0].radius, c.radius, 0.02) << c.range;
    EXPECT_LT((d[0].position - at).norm(), 0.03) << c.range;
    EXPECT_NEAR(d[0].range, c.range, 0.03);
    EXPECT_NEAR(d[0].bearing, c.bearing, 0.3 * kPi / 180.0);
    const Neighbour n = to_neighbour(d[0], Eigen::Vector2d(1.0, 1.0));
    EXPECT_TRUE(n.is_obstacle);
    EXPECT_EQ(n.velocity, Eigen::Vector2d::Zero());
    EXPECT_EQ(n.radius, d[0].radius);
  }
}

TEST(DetectBodies, BodiesCutByTheImageEdgeAreFittedOnTheArcThatShows) {
  // From bearing 0.4 on, the robot 3 m away leaves the image on the left; the obstacle, 5 m
  // away on the right, is cut from 0.5 on. Both are found where they are while an arc shows.
  const Pose q{0.0, 0.0, 0.0};
  for (double b = 0.40; b < 0.70; b += 0.03) {
    const Eigen::Vector2d robot = polar(q, 3.0, b), obstacle = polar(q, 5.0, -b);
    const std::vector<Detection> d =
        detect(q, {robot_body(1, robot), obstacle_body(0, obstacle, 1.0, 1.0)}, 1);
    for (const Detection& x : d) {
      const Eigen::Vector2d truth = x.is_obstacle ? obstacle : robot;
      EXPECT_LT((x.position - truth).norm(), 0.01) << b << " " << x.is_obstacle;
      EXPECT_NEAR(x.radius, x.is_obstacle ? 1.0 : 0.0, 0.01) << b;
    }
    EXPECT_EQ(d.size(), b < 0.6 ? 2u : 1u) << b;
  }
}

TEST(DetectBodies, IgnoresItsOwnIdFewPixelsAndUnknownIds) {
  const Pose q{0.0, 0.0, 0.0};
  View v = render(q, {robot_body(1, {4.0, 0.0})});
  // The observer's own id and one beyond every body, painted over the robot.
  for (std::size_t i = 0; i < v.ids.pixels.size(); ++i) {
    if (v.ids.pixels[i] == robot_body_id(1)) v.ids.pixels[i] = i % 2 ? robot_body_id(0) : 99;
  }
  EXPECT_TRUE(detect_bodies(v.depth, v.ids, v.cam, v.k, q, 0, 0, params()).empty());
  // A body at 60 m is a handful of pixels: below min_pixels.
  const View far = render(q, {robot_body(2, {60.0, 0.0})});
  PerceptionParams p = params();
  EXPECT_TRUE(detect_bodies(far.depth, far.ids, far.cam, far.k, q, 0, 0, p).empty());
  p.min_pixels = 1;
  EXPECT_EQ(detect_bodies(far.depth, far.ids, far.cam, far.k, q, 0, 0, p).size(), 1u);
}

TEST(DetectBodies, ImagesOfAnotherSizeAreRefused) {
  const Pose q{0.0, 0.0, 0.0};
  View v = render(q, {});
  v.ids.width = 10;
  try {
    detect_bodies(v.depth, v.ids, v.cam, v.k, q, 0, 0, params());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("id image 10 x 240"), std::string::npos) << e.what();
  }
}

TEST(ScoreFrame, CountsRecallPrecisionAndErrors) {
  AvoidanceParams ap;
  ap.R_d = 6.0;
  ap.alpha = kAlpha;
  const Pose q{0.0, 0.0, 0.0};
  const Eigen::Vector2d eye(0.3, 0.0);
  // Robot 1 in view and seen; robot 2 in view, missed; obstacle 0 in view (7.3 m to its
  // centre, 5.8 m to its surface) and seen; robot 0 is the observer.
  const std::vector<TrueBody> truth = {{{0.0, 0.0}, kBody, 0, false},
                                       {{4.0, 0.5}, kBody, 1, false},
                                       {{5.5, -1.0}, kBody, 2, false},
                                       {{7.0, -2.0}, 1.5, 0, true}};
  Detection r1;
  r1.index = 1;
  r1.position = {4.0, 0.52};
  r1.range = r1.position.norm();
  r1.bearing = std::atan2(0.52, 4.0);
  Detection o0;
  o0.index = 0;
  o0.is_obstacle = true;
  o0.position = {7.0, -2.0};
  o0.radius = 1.4;
  o0.range = o0.position.norm();
  o0.bearing = std::atan2(-2.0, 7.0);
  // A far robot estimated inside the cone though truly outside R_d: a false detection.
  Detection ghost;
  ghost.index = 2;
  ghost.position = {5.9, -1.0};
  PerceptionScore s;
  const std::vector<TrueBody> truth_far = {
      truth[0], truth[1], {{7.5, -1.0}, kBody, 2, false}, truth[3]};
  score_frame(ap, q, 0, eye, truth, {r1, o0}, s);
  EXPECT_EQ(s.frames, 1);
  EXPECT_EQ(s.truth_in_view, 3);
  EXPECT_EQ(s.found, 2);
  EXPECT_EQ(s.truth_unoccluded, 3);
  EXPECT_EQ(s.detected_in_view, 2);
  EXPECT_EQ(s.detected_correct, 2);
  ASSERT_EQ(s.range_error.size(), 2u);
  EXPECT_NEAR(s.range_error[0], std::abs(r1.range - std::hypot(4.0, 0.5)), 1e-12);
  ASSERT_EQ(s.radius_error.size(), 1u);
  EXPECT_NEAR(s.radius_error[0], -0.1, 1e-12);
  EXPECT_NEAR(s.recall(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(s.precision(), 1.0);

  PerceptionScore g;
  score_frame(ap, q, 0, eye, truth_far, {r1, ghost}, g);
  EXPECT_EQ(g.truth_in_view, 2);  // robot 1 and the obstacle
  EXPECT_EQ(g.detected_in_view, 2);
  EXPECT_EQ(g.detected_correct, 1);
  EXPECT_EQ(g.precision(), 0.5);
  // Robot 2 stands between the camera and robot 1's centre: robot 1 counts as occluded.
  PerceptionScore h;
  const std::vector<TrueBody> blocked = {truth[0], truth[1], {{2.0, 0.25}, kBody, 2, false}};
  score_frame(ap, q, 0, eye, blocked, {}, h);
  EXPECT_EQ(h.truth_in_view, 2);
  EXPECT_EQ(h.truth_unoccluded, 1);
  EXPECT_EQ(h.recall(), 0.0);
  EXPECT_EQ(PerceptionScore{}.recall(), 1.0);
}

TEST(TrackedVelocity, AMoveAtUpToOneAndAHalfTopSpeedsIsAVelocityAJumpIsNot) {
  const Eigen::Vector2d a(1.0, 2.0);
  // 0.05 s frames, top speed 2 m/s: 0.1 m is 2 m/s, 0.15 m the bound, 0.2 m a jump.
  const auto v = tracked_velocity(a, a + Eigen::Vector2d(0.1, 0.0), 0.05, 2.0);
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(v->x(), 2.0, 1e-12);
  EXPECT_NEAR(v->y(), 0.0, 1e-12);
  EXPECT_TRUE(tracked_velocity(a, a + Eigen::Vector2d(0.0, 0.149), 0.05, 2.0).has_value());
  EXPECT_FALSE(tracked_velocity(a, a + Eigen::Vector2d(0.0, 0.2), 0.05, 2.0).has_value());
  EXPECT_FALSE(tracked_velocity(a, Eigen::Vector2d(NAN, 0.0), 0.05, 2.0).has_value());
  // Without a top speed (the ideal profile) any finite move is a velocity.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(tracked_velocity(a, a + Eigen::Vector2d(50.0, 0.0), 0.05, inf).has_value());
}

}  // namespace
}  // namespace covsim
