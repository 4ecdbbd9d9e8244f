// The core's exact 2D visibility (core/visibility.hpp) against what the renderer's robot camera
// sees: the ground cells of a footprint among tall cylinders, each projected into the camera's
// depth image and called seen where the depth there is that of the ground cell itself.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "covsim/core/camera.hpp"
#include "covsim/core/coverage_map.hpp"
#include "covsim/core/visibility.hpp"
#include "covsim/io/mesh_loader.hpp"
#include "covsim/render/camera_math.hpp"
#include "covsim/render/renderer.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

TEST(VisibilityRender, CoreVisibilityMatchesTheCameraDepth) {
  RenderOptions o;
  o.robot_mesh = load_mesh(fs::path(COVSIM_ASSET_DIR) / "robot.obj");
  o.obstacle_mesh = load_mesh(fs::path(COVSIM_ASSET_DIR) / "cylinder.obj");
  // High and pitched down, so that the footprint's far cells lie well below the horizon: a
  // 0.1 m cell at R = 6 m spans about 3 pixels down the image, more nearer.
  o.camera.width = 640;
  o.camera.height = 480;
  o.camera.mount_x = 0.3;
  o.camera.mount_z = 2.0;
  o.camera.pitch = 0.45;
  o.overview_width = 64;
  o.overview_height = 64;
  Renderer renderer(o);

  RenderScene scene;
  scene.domain = {0, 0, 20, 20};
  scene.sensing = SensingParams{6.0, kPi / 6.0};
  const Pose robot{4.0, 10.0, 0.1};
  scene.robots = {robot};
  scene.robot_colours = {Eigen::Vector3f(0.2f, 0.4f, 0.9f)};
  // Taller than the camera: the ground behind each is hidden whole.
  scene.obstacles = {{{7.5, 10.9}, 0.5, 3.0}, {{8.6, 8.9}, 0.4, 3.0}, {{6.0, 11.8}, 0.3, 3.0}};
  BgrImage colour;
  DepthImage depth;
  renderer.robot_camera(scene, 0, colour, &depth);
  ASSERT_EQ(depth.width, o.camera.width);
  ASSERT_EQ(depth.height, o.camera.height);

  const Grid g = make_grid(scene.domain, 0.1);
  Viewpoint view;
  view.eye = robot.position() +
             o.camera.mount_x * Eigen::Vector2d(std::cos(robot.theta), std::sin(robot.theta));
  for (const Obstacle& ob : scene.obstacles) view.discs.push_back({ob.centre, ob.radius});
  const auto seen_in_core = [&](int ix, int iy) {
    return visible(view.eye, {g.centre_x(ix), g.centre_y(iy)}, view.discs);
  };
  const Eigen::Matrix4d world_to_eye = render::robot_camera_view(robot, o.camera);
  const CameraIntrinsics k =
      camera_intrinsics(o.camera, scene.sensing.alpha, camera_far_plane(scene.domain, 6.0));

  int compared = 0, agree = 0, hidden_compared = 0;
  for (int iy = 0; iy < g.ny; ++iy) {
    for (int ix = 0; ix < g.nx; ++ix) {
      const Eigen::Vector2d p(g.centre_x(ix), g.centre_y(iy));
      const Eigen::Vector2d rel = p - robot.position();
      const double bearing = std::remainder(std::atan2(rel.y(), rel.x()) - robot.theta, 2 * kPi);
      if (rel.norm() >= scene.sensing.R || std::abs(bearing) >= scene.sensing.alpha) continue;
      bool in_d = true;
      for (const Obstacle& ob : scene.obstacles) in_d &= (p - ob.centre).norm() >= ob.radius;
      if (!in_d) continue;
      // Two cells or more from any edge of the visibility.
      const bool seen = seen_in_core(ix, iy);
      bool interior = true;
      for (int dy = -2; dy <= 2 && interior; ++dy) {
        for (int dx = -2; dx <= 2 && interior; ++dx)
          interior = seen_in_core(ix + dx, iy + dy) == seen;
      }
      if (!interior) continue;
      // Optical frame: X right, Y down, Z along the axis (eye frame: x right, y up, -z ahead).
      const Eigen::Vector4d eye = world_to_eye * Eigen::Vector4d(p.x(), p.y(), 0.0, 1.0);
      const double Z = -eye.z();
      if (Z <= k.near_plane) continue;
      const double u = k.fx * eye.x() / Z + k.cx, v = k.fy * -eye.y() / Z + k.cy;
      const int col = static_cast<int>(std::lround(u)), row = static_cast<int>(std::lround(v));
      if (col < 2 || row < 2 || col >= k.width - 2 || row >= k.height - 2) continue;
      const float d = depth.pixels[static_cast<std::size_t>(row) * depth.width + col];
      // The pixel centre is within half a pixel of the cell's centre on the ground: a few cm
      // of depth; anything hiding the cell is a cylinder at least its radius nearer.
      const bool seen_by_camera = d > 0.0f && d >= Z - 0.1;
      ++compared;
      agree += seen_by_camera == seen;
      hidden_compared += !seen;
    }
  }
  std::printf("compared %d cells (%d hidden), %d agree\n", compared, hidden_compared, agree);
  ASSERT_GT(compared, 800);
  ASSERT_GT(hidden_compared, 150);
  EXPECT_GE(agree, 0.99 * compared);
}

}  // namespace
}  // namespace covsim
