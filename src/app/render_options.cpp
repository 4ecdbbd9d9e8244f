#include "covsim/app/render_options.hpp"

#include <algorithm>

#include "covsim/io/mesh_loader.hpp"
#include "covsim/render/builtin_meshes.hpp"

namespace covsim {

Eigen::Vector3f robot_colour(std::size_t i) {
  static const float kPalette[10][3] = {
      {0.12f, 0.47f, 0.71f}, {0.84f, 0.15f, 0.16f}, {0.17f, 0.63f, 0.17f}, {1.00f, 0.50f, 0.05f},
      {0.58f, 0.40f, 0.74f}, {0.55f, 0.34f, 0.29f}, {0.89f, 0.47f, 0.76f}, {0.50f, 0.50f, 0.50f},
      {0.74f, 0.74f, 0.13f}, {0.09f, 0.75f, 0.81f}};
  const float* c = kPalette[i % 10];
  return {c[0], c[1], c[2]};
}

Eigen::Vector3f obstacle_colour(const Scene& scene) {
  TriangleMesh mesh;
  try {
    mesh = load_mesh(scene.render.obstacle_mesh);
  } catch (const AssetError&) {
    mesh = render::default_obstacle_mesh();
  }
  if (mesh.vertices.empty()) mesh = render::default_obstacle_mesh();
  if (mesh.colours.size() != mesh.vertices.size()) return {1.0f, 1.0f, 1.0f};
  float top = mesh.vertices[0].z(), bottom = top;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    top = std::max(top, v.z());
    bottom = std::min(bottom, v.z());
  }
  // The mean colour of the vertices at the top.
  const float near_top = top - 1e-3f * std::max(top - bottom, 1e-6f);
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  int n = 0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (mesh.vertices[i].z() < near_top) continue;
    sum += mesh.colours[i];
    ++n;
  }
  return sum / static_cast<float>(n);
}

RenderScene render_scene(const Scene& scene, const std::vector<Pose>& poses,
                         const std::vector<std::optional<Eigen::Vector2d>>& waypoints) {
  RenderScene f;
  f.domain = scene.domain;
  f.robots = poses;
  for (std::size_t i = 0; i < poses.size(); ++i) f.robot_colours.push_back(robot_colour(i));
  f.obstacles = scene.obstacles;
  f.sensing = scene.sensing;
  for (const auto& w : waypoints) {
    if (w) f.waypoints.push_back(*w);
  }
  return f;
}

RenderOptions render_options(const Scene& s, std::optional<int> device) {
  RenderOptions o;
  o.device = device;
  o.robot_mesh = s.robot_mesh_data ? *s.robot_mesh_data : load_mesh(s.robot_mesh);
  o.robot_radius = s.profile.body_radius;
  o.obstacle_mesh =
      s.obstacle_mesh_data ? *s.obstacle_mesh_data : load_mesh(s.render.obstacle_mesh);
  o.camera = s.render.camera;
  o.overview_width = s.render.overview_width;
  o.overview_height = s.render.overview_height;
  o.samples = s.render.samples;
  return o;
}

std::shared_ptr<Renderer> open_renderer(const Scene& s, bool frames, std::optional<int> device) {
  const bool perception = s.perception == PerceptionSource::camera;
  if (!frames && !perception) return nullptr;
  RenderOptions o = render_options(s, device);
  // The sensor's depth and ids are single-sampled whatever this says.
  if (!frames) o.samples = 1;
  return std::make_shared<Renderer>(o);
}

}  // namespace covsim
