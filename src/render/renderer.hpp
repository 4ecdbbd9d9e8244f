// Off-screen rendering with EGL + OpenGL 3.3 core: each robot's forward camera (colour, depth
// and body ids) and a top-down overview with the coverage map on the ground. EGL and GL live
// in src/render and nowhere else; this header includes neither.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "covsim/core/camera.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/image.hpp"
#include "covsim/core/mesh.hpp"
#include "covsim/core/sensing.hpp"
#include "covsim/render/render_error.hpp"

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
  /// The robots' body radius, m: the robot mesh is scaled evenly so that its farthest vertex
  /// from its axis lies this far out, as the physics' body; 0 draws the mesh as it is.
  double robot_radius = 0.0;
  TriangleMesh obstacle_mesh;  ///< unit cylinder (radius 1, height 1, base at z = 0)
  CameraSpec camera;
  int overview_width = 500;
  int overview_height = 500;
  /// Multisampling of the colour images: samples per pixel, 1..16 (1: none), or 0 for 4 on a GPU
  /// and 1 on a software rasteriser; at most what the device offers (Renderer::samples() says
  /// what it got). Depth and ids are never blended.
  int samples = 4;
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

  /// Samples per pixel of the colour images: RenderOptions::samples, clamped to GL_MAX_SAMPLES
  /// (1: no multisampling).
  int samples() const;

  /// What robot i's camera sees, out to camera_far_plane(scene.domain, scene.sensing.R): the
  /// lit scene under a sky, the ground with a 1 m grid and the arc at R of the robot's cone.
  /// Fills colour (and depth, ids when not null) at the camera's size. Depth is in metres
  /// along the optical axis, 0 where nothing was drawn (the sky); depth and ids are those of
  /// robot_sensor, one surface per pixel centre. The robot's own body is not drawn.
  void robot_camera(const RenderScene& scene, std::size_t robot, BgrImage& colour,
                    DepthImage* depth, IdImage* ids = nullptr);
  /// Robot i's camera as the perception reads it, without colour: depth as robot_camera's and
  /// each pixel's body id (robot_body_id, obstacle_body_id of core/camera.hpp; 0 for the
  /// ground and the sky), single-sampled at the pixel centres.
  void robot_sensor(const RenderScene& scene, std::size_t robot, DepthImage& depth, IdImage& ids);
  /// Top-down orthographic view of D: the ground shows scene.overview_ground, with obstacles,
  /// robots, their footprints outlined in white and the waypoints.
  void overview(const RenderScene& scene, BgrImage& colour);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace covsim
