// Off-screen rendering with EGL + OpenGL 3.3 core: each robot's forward camera (colour and
// depth) and a top-down overview with the coverage map on the ground. EGL and GL live in
// src/render and nowhere else; this header includes neither.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/geometry.hpp"
#include "core/image.hpp"
#include "core/mesh.hpp"
#include "core/sensing.hpp"
#include "render/render_error.hpp"

namespace covsim {

/// Everything one frame shows, as plain data.
struct RenderScene {
  Domain domain;
  std::vector<Pose> robots;
  std::vector<Eigen::Vector3f> robot_colours;  ///< RGB in [0, 1], one per robot
  std::vector<Obstacle> obstacles;
  SensingParams sensing;
  std::vector<Eigen::Vector2d> waypoints;
  /// Coverage maps on the ground, one pixel per cell over D, row 0 = the top (y = ymax) row.
  const BgrImage* overview_ground = nullptr;  ///< the global map; null: plain ground
  std::vector<const BgrImage*>
      robot_ground;  ///< per robot, its own map; empty or null: the overview's
};

struct RenderOptions {
  std::optional<int>
      device;  ///< EGL device index; default: COVSIM_EGL_DEVICE, else the first GPU, else software
  TriangleMesh robot_mesh;
  TriangleMesh obstacle_mesh;  ///< unit cylinder (radius 1, height 1, base at z = 0)
  CameraSpec camera;
  int overview_width = 500;
  int overview_height = 500;
};

class Renderer {
 public:
  /// Creates the EGL context and uploads the meshes. Throws RenderError that says what was
  /// tried when no EGL display can be made, or names the bad setting (e.g. a resolution).
  explicit Renderer(const RenderOptions& opt);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The EGL device chosen (e.g. "EGL device 1 (software: llvmpipe)" or "surfaceless") and
  /// GL_RENDERER.
  const std::string& device() const;
  const std::string& gl_renderer() const;

  /// What robot i's camera sees. Fills colour (and depth when not null) at the camera's size;
  /// depth is in metres along the optical axis, 0 where nothing lies between the near and far
  /// planes.
  void robot_camera(const RenderScene& scene, std::size_t robot, BgrImage& colour,
                    DepthImage* depth);
  /// Top-down orthographic view of D: the ground shows scene.overview_ground, with obstacles,
  /// robots, their footprints outlined in white and the waypoints.
  void overview(const RenderScene& scene, BgrImage& colour);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace covsim
