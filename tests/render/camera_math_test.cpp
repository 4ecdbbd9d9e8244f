// The renderer's camera matrices without GL: where the robot camera looks and how far it sees,
// its pinhole intrinsics, the overview's window onto D, and depth read back into metres.
#include "covsim/render/camera_math.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <utility>

namespace covsim::render {
namespace {

// Clip coordinates divided by w.
Eigen::Vector3d ndc(const Eigen::Matrix4d& m, const Eigen::Vector3d& p) {
  const Eigen::Vector4d c = m * p.homogeneous();
  return c.head<3>() / c.w();
}

CameraSpec camera() {
  CameraSpec c;
  c.width = 320;
  c.height = 240;
  c.mount_x = 0.3;
  c.mount_z = 0.35;
  c.pitch = 0.0;
  c.near_plane = 0.05;
  return c;
}

TEST(RobotCameraView, EyeAtTheMountLookingAlongTheHeading) {
  const Pose p{2.0, -1.0, 0.7};
  const CameraSpec c = camera();
  const Eigen::Matrix4d v = robot_camera_view(p, c);
  const Eigen::Vector3d heading(std::cos(p.theta), std::sin(p.theta), 0.0);
  const Eigen::Vector3d left(-std::sin(p.theta), std::cos(p.theta), 0.0);
  const Eigen::Vector3d mount = Eigen::Vector3d(p.x, p.y, c.mount_z) + c.mount_x * heading;
  EXPECT_LT((v * mount.homogeneous()).head<3>().norm(), 1e-12);
  const Eigen::Vector4d ahead = v * (mount + 3.0 * heading).homogeneous();
  EXPECT_NEAR(ahead.z(), -3.0, 1e-12);  // -z is forward
  EXPECT_NEAR(ahead.x(), 0.0, 1e-12);
  EXPECT_LT((v * (mount + left).homogeneous()).x(), -0.99);                     // x is right
  EXPECT_GT((v * (mount + Eigen::Vector3d::UnitZ()).homogeneous()).y(), 0.99);  // y is up
}

TEST(RobotCameraView, PitchLooksDown) {
  CameraSpec c = camera();
  c.pitch = 0.2;
  const Eigen::Matrix4d v = robot_camera_view(Pose{}, c);
  // The ground point where the optical axis meets it lies straight ahead of the eye.
  const double reach = c.mount_z / std::tan(c.pitch);
  const Eigen::Vector4d e = v * Eigen::Vector3d(c.mount_x + reach, 0.0, 0.0).homogeneous();
  EXPECT_NEAR(e.x(), 0.0, 1e-12);
  EXPECT_NEAR(e.y(), 0.0, 1e-12);
  EXPECT_NEAR(e.z(), -std::hypot(reach, c.mount_z), 1e-12);
}

TEST(RobotCameraProjection, ConeEdgesAtTheImageSidesAndDepthRange) {
  const CameraSpec c = camera();
  const double alpha = kPi / 6, far = 6.0;
  const Eigen::Matrix4d proj = robot_camera_projection(c, alpha, far);
  // Eye space: bearing +alpha (left) at the left edge, -alpha at the right.
  const double d = 2.0;
  EXPECT_NEAR(ndc(proj, {-d * std::tan(alpha), 0.0, -d}).x(), -1.0, 1e-12);
  EXPECT_NEAR(ndc(proj, {d * std::tan(alpha), 0.0, -d}).x(), 1.0, 1e-12);
  // Square pixels: the vertical half-extent is tan(alpha) / aspect.
  const double aspect = static_cast<double>(c.width) / c.height;
  EXPECT_NEAR(ndc(proj, {0.0, d * std::tan(alpha) / aspect, -d}).y(), 1.0, 1e-12);
  EXPECT_NEAR(ndc(proj, {0.0, 0.0, -c.near_plane}).z(), -1.0, 1e-12);
  EXPECT_NEAR(ndc(proj, {0.0, 0.0, -far}).z(), 1.0, 1e-12);
}

TEST(RobotCameraProjection, DepthMetresInvertsTheWindowDepth) {
  const CameraSpec c = camera();
  // The paper's D (25 m square) and R = 6: the cameras see out to 59.4 m.
  const double far = camera_far_plane(Domain{0, 0, 25, 25}, 6.0);
  ASSERT_GT(far, 59.0);
  const Eigen::Matrix4d proj = robot_camera_projection(c, kPi / 6, far);
  for (double z : {0.05, 0.3, 1.0, 2.5, 5.9, 6.1, 20.0, 59.0}) {
    const double window = 0.5 * ndc(proj, {0.1, -0.2, -z}).z() + 0.5;
    EXPECT_NEAR(depth_metres(window, c.near_plane, far), z, 1e-5 * z) << z;
    // A 24-bit depth buffer's step there stays far below a centimetre.
    const double step = 1.0 / (1 << 24);
    EXPECT_LT(depth_metres(window + step, c.near_plane, far) - z, 0.01) << z;
  }
  EXPECT_EQ(depth_metres(1.0, c.near_plane, far), 0.0f);  // nothing drawn
}

TEST(RobotCameraProjection, IntrinsicsAreThePinholeOfTheProjection) {
  // A world point through view and projection to the window, as GL maps it (pixel centres at
  // half-integers, rows from the bottom), lands at u = fx X / Z + cx, v = fy Y / Z + cy of
  // camera_intrinsics in the optical frame (X right, Y down, Z ahead).
  for (const auto& [w, h] : {std::pair{320, 240}, std::pair{160, 120}, std::pair{640, 360}}) {
    CameraSpec c = camera();
    c.width = w;
    c.height = h;
    c.pitch = 0.12;
    const double alpha = kPi / 5, far = 60.0;
    const CameraIntrinsics k = camera_intrinsics(c, alpha, far);
    EXPECT_EQ(k.width, w);
    EXPECT_EQ(k.height, h);
    EXPECT_DOUBLE_EQ(k.fx, k.fy);
    EXPECT_DOUBLE_EQ(k.far_plane, far);
    const Pose pose{1.5, -2.0, 0.8};
    const Eigen::Matrix4d view = robot_camera_view(pose, c);
    const Eigen::Matrix4d proj = robot_camera_projection(c, alpha, far);
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(4.0, 1.0, 0.0), Eigen::Vector3d(3.0, -0.5, 1.2),
          Eigen::Vector3d(10.0, 6.0, 0.3), Eigen::Vector3d(2.6, -0.8, 0.05)}) {
      const Eigen::Vector3d e = (view * p.homogeneous()).head<3>();
      const double X = e.x(), Y = -e.y(), Z = -e.z();
      ASSERT_GT(Z, c.near_plane);
      const Eigen::Vector3d n = ndc(proj * view, p);
      const double u = 0.5 * (n.x() + 1.0) * w - 0.5;
      const double v = h - 0.5 * (n.y() + 1.0) * h - 0.5;  // rows from the top
      EXPECT_NEAR(u, k.fx * X / Z + k.cx, 1e-9) << w << " x " << h;
      EXPECT_NEAR(v, k.fy * Y / Z + k.cy, 1e-9) << w << " x " << h;
    }
  }
}

TEST(OverviewWindow, FramesTheDomainWithAMarginAndSquarePixels) {
  const Domain d{-2, 1, 10, 10};  // 12 x 9 m
  for (const auto& [w, h] : {std::pair{240, 180}, std::pair{500, 500}, std::pair{300, 100}}) {
    const OverviewWindow win = overview_window(d, w, h);
    EXPECT_DOUBLE_EQ(win.cx, 4.0);
    EXPECT_DOUBLE_EQ(win.cy, 5.5);
    EXPECT_NEAR(2 * win.hx / w, 2 * win.hy / h, 1e-12) << w << " x " << h;  // square pixels
    EXPECT_DOUBLE_EQ(win.metres_per_pixel, 2 * win.hx / w);
    // At least 4 % of the larger side around D, exactly that along the tighter axis.
    const double m = 0.04 * 12.0;
    EXPECT_GE(win.hx, 6.0 + m - 1e-12);
    EXPECT_GE(win.hy, 4.5 + m - 1e-12);
    EXPECT_TRUE(std::abs(win.hx - (6.0 + m)) < 1e-12 || std::abs(win.hy - (4.5 + m)) < 1e-12);
    EXPECT_DOUBLE_EQ(win.left(), win.cx - win.hx);
    EXPECT_DOUBLE_EQ(win.top(), win.cy + win.hy);
  }
}

TEST(OverviewProjection, WindowToClipSpaceHigherIsNearer) {
  const OverviewWindow win = overview_window(Domain{0, 0, 12, 9}, 240, 180);
  const Eigen::Matrix4d proj = overview_projection(win, -1.0, 10.0);
  const Eigen::Vector3d top_left = ndc(proj, {win.left(), win.top(), 0.0});
  EXPECT_NEAR(top_left.x(), -1.0, 1e-12);
  EXPECT_NEAR(top_left.y(), 1.0, 1e-12);
  const Eigen::Vector3d bottom_right = ndc(proj, {win.cx + win.hx, win.cy - win.hy, 0.0});
  EXPECT_NEAR(bottom_right.x(), 1.0, 1e-12);
  EXPECT_NEAR(bottom_right.y(), -1.0, 1e-12);
  EXPECT_NEAR(ndc(proj, {0, 0, -1.0}).z(), 1.0, 1e-12);
  EXPECT_NEAR(ndc(proj, {0, 0, 10.0}).z(), -1.0, 1e-12);
  EXPECT_LT(ndc(proj, {0, 0, 2.0}).z(), ndc(proj, {0, 0, 1.0}).z());
}

}  // namespace
}  // namespace covsim::render
