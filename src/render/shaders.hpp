// GLSL 3.30 core sources of the renderer's programs. Plain text: no GL here.
#pragma once

namespace covsim::render {

struct ShaderSource {
  const char* name;  ///< for error messages: "compiling the <name> shader"
  const char* vertex;
  const char* fragment;      ///< compiled after kFragmentPrelude and `defines`
  const char* defines = "";  ///< #define lines that choose a variant of `fragment`
};

/// The start of every fragment shader: #version, the light (ambient plus one directional
/// light, lit() gives an up-facing surface exactly its albedo) and the haze towards the far
/// plane (fogged()), with their uniforms.
extern const char* const kFragmentPrelude;

/// Lit meshes (robots, obstacles): vertex colour x u_colour, hazed with distance.
extern const ShaderSource kMeshShader;
/// The ground plane: a quad over u_extent from the unit square, showing u_texture over D
/// (row 0 = the top, y = ymax) or u_plain, and u_outside beyond D (the overview's).
extern const ShaderSource kGroundShader;
/// The same in a robot camera: with a 1 m / 5 m grid, the arc of radius R of the cone at
/// u_robot, and the haze.
extern const ShaderSource kCameraGroundShader;
/// The sky behind everything: a vertical gradient up from the horizon.
extern const ShaderSource kSkyShader;
/// Flat-coloured triangles: footprint outlines and waypoint markers.
extern const ShaderSource kLineShader;
/// Meshes and the ground writing u_id into an unsigned-integer target (the body-id image).
/// Their vertex shaders are the colour pass's, with an invariant gl_Position, so both passes
/// rasterise the same depths.
extern const ShaderSource kMeshIdShader;
extern const ShaderSource kGroundIdShader;

}  // namespace covsim::render
