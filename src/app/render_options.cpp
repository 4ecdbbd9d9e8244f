#include "app/render_options.hpp"

#include "io/mesh_loader.hpp"

namespace covsim {

RenderOptions render_options(const Scene& s, std::optional<int> device) {
  RenderOptions o;
  o.device = device;
  o.robot_mesh = load_mesh(s.robot_mesh);
  o.robot_radius = s.profile.body_radius;
  o.obstacle_mesh = load_mesh(s.render.obstacle_mesh);
  o.camera = s.render.camera;
  o.overview_width = s.render.overview_width;
  o.overview_height = s.render.overview_height;
  o.samples = s.render.samples;
  return o;
}

}  // namespace covsim
