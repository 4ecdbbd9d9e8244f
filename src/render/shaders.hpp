// GLSL 3.30 core sources of the renderer's three programs. Plain text: no GL here.
#pragma once

namespace covsim::render {

struct ShaderSource {
  const char* name;  ///< for error messages: "compiling the <name> shader"
  const char* vertex;
  const char* fragment;
};

/// Lit meshes (robots, obstacles): half-Lambert shading of vertex colour x u_colour.
extern const ShaderSource kMeshShader;
/// The ground plane: a quad over u_extent from the unit square, showing u_texture over D
/// (row 0 = the top, y = ymax) or u_plain, and u_outside beyond D.
extern const ShaderSource kGroundShader;
/// Flat-coloured triangles: footprint outlines and waypoint markers.
extern const ShaderSource kLineShader;

}  // namespace covsim::render
