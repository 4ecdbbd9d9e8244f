#include "covsim/render/shaders.hpp"

namespace covsim::render {

const char* const kFragmentPrelude = R"(#version 330 core
uniform vec3 u_light_dir;   // towards the sun, unit, z > 0
uniform vec4 u_depth_row;   // a world point's distance along the optical axis: dot(row, (p, 1))
uniform float u_fog_far;    // the far plane (m); 0: no fog
uniform vec3 u_fog_colour;  // the sky at the horizon

// Ambient plus the sun, wrapped (squared half-Lambert) so that sides turned away from it still
// show their shape, and scaled so that an up-facing surface is lit exactly 1: the ground's
// coverage colours read true.
float wrapped(float cos_sun) { return (0.5 + 0.5 * cos_sun) * (0.5 + 0.5 * cos_sun); }
vec3 lit(vec3 albedo, vec3 n) {
  return albedo * (0.35 + 0.65 * wrapped(dot(n, u_light_dir)) / wrapped(u_light_dir.z));
}

// Haze by distance along the optical axis, complete at the far plane, where the ground is cut:
// the cut then meets the sky's horizon colour without a seam.
vec3 fogged(vec3 c, vec3 world) {
  if (u_fog_far <= 0.0) return c;
  float t = clamp(dot(u_depth_row, vec4(world, 1.0)) / u_fog_far, 0.0, 1.0);
  return mix(c, u_fog_colour, t);
}
)";

namespace {

const char* const kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
// The colour and id passes share this shader: invariant, they rasterise the same depths.
invariant gl_Position;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_colour;
void main() {
  vec4 world = u_model * vec4(a_pos, 1.0);
  gl_Position = u_view_proj * world;
  v_world = world.xyz;
  v_normal = u_normal_matrix * a_normal;
  v_colour = a_colour;
}
)";

const char* const kMeshFs = R"(
in vec3 v_world;
in vec3 v_normal;
in vec3 v_colour;
uniform vec3 u_colour;
out vec4 o_colour;
void main() {
  float len = length(v_normal);
  vec3 n = len > 0.0 ? v_normal / len : vec3(0.0, 0.0, 1.0);
  o_colour = vec4(fogged(lit(v_colour * u_colour, n), v_world), 1.0);
}
)";

// A quad over `u_extent` (xmin, ymin, xmax, ymax) at z = 0 from the unit square.
const char* const kGroundVs = R"(#version 330 core
layout(location = 0) in vec2 a_unit;
uniform mat4 u_view_proj;
uniform vec4 u_extent;
invariant gl_Position;
out vec2 v_xy;
void main() {
  v_xy = mix(u_extent.xy, u_extent.zw, a_unit);
  gl_Position = u_view_proj * vec4(v_xy, 0.0, 1.0);
}
)";

// Inside D: the coverage image (row 0 = the top, y = ymax) or plain ground; outside: darker.
// Built twice: with ROBOT_CAMERA defined it adds a 1 m grid (every fifth line stronger) and
// the sensing range's arc, lines of constant width in pixels, antialiased by their
// screen-space derivatives, and the haze. (A branch on a uniform would not do: llvmpipe runs
// both sides, and the overview would pay for the marks at every pixel.)
const char* const kGroundFs = R"(
in vec2 v_xy;
uniform vec4 u_domain;
uniform int u_textured;
uniform sampler2D u_texture;
uniform vec3 u_plain;
uniform vec3 u_outside;
uniform vec4 u_robot;  // x, y, cos(theta), sin(theta)
uniform vec2 u_range;  // R, cos(alpha)
out vec4 o_colour;

// Coverage of a line of half-width `half_px` pixels at distance d (m), where a pixel spans
// 1 / per_px (m).
float line(float d, float per_px, float half_px) {
  return clamp(half_px + 0.5 - d * per_px, 0.0, 1.0);
}

// Lines at the integers of q, of which a pixel spans 1 / per_px; faded out where they would
// crowd closer than a few pixels (a pixel spanning more than 1/12 of the spacing).
float grid(vec2 q, vec2 per_px, float half_px) {
  vec2 d = abs(fract(q + 0.5) - 0.5);
  vec2 fade = clamp(per_px * (1.0 / 6.0) - 1.0, 0.0, 1.0);
  return max(line(d.x, per_px.x, half_px) * fade.x, line(d.y, per_px.y, half_px) * fade.y);
}

void main() {
  bool inside = all(greaterThanEqual(v_xy, u_domain.xy)) && all(lessThanEqual(v_xy, u_domain.zw));
  vec3 c = u_outside;
  if (inside) {
    if (u_textured != 0) {
      vec2 uv = vec2((v_xy.x - u_domain.x) / (u_domain.z - u_domain.x),
                     (u_domain.w - v_xy.y) / (u_domain.w - u_domain.y));
      c = texture(u_texture, uv).rgb;
    } else {
      c = u_plain;
    }
  }
  // Lit as every surface is, which for the ground's up-facing normal is exactly c: no lit().
#ifdef ROBOT_CAMERA
  {
    vec2 per_px = 1.0 / max(fwidth(v_xy), vec2(1e-6));
    float g = max(0.18 * grid(v_xy, per_px, 0.5), 0.35 * grid(0.2 * v_xy, 5.0 * per_px, 0.75));
    vec3 ink = dot(c, vec3(0.30, 0.59, 0.11)) > 0.35 ? vec3(0.0) : vec3(1.0);
    c = mix(c, ink, g);
    vec2 rel = v_xy - u_robot.xy;
    float dist = length(rel);
    float arc_per_px = 1.0 / max(fwidth(dist), 1e-6);
    float arc_d = abs(dist - u_range.x);
    float in_cone = step(u_range.y * dist, dot(rel, u_robot.zw));
    c = mix(c, vec3(0.0), 0.6 * line(arc_d, arc_per_px, 2.5) * in_cone);
    c = mix(c, vec3(1.0), line(arc_d, arc_per_px, 1.25) * in_cone);
  }
  c = fogged(c, vec3(v_xy, 0.0));
#endif
  o_colour = vec4(c, 1.0);
}
)";

// A quad from the horizon (NDC y u_bottom) to the top of the screen, just in front of the far
// plane: drawn last with the usual GL_LESS it fills only what nothing else covered (the ground
// it hides beyond 0.99 of the far plane is all haze, the sky's own colour).
const char* const kSkyVs = R"(#version 330 core
uniform float u_bottom;
void main() {
  vec2 p = vec2((gl_VertexID & 1) == 0 ? -1.0 : 1.0, gl_VertexID < 2 ? u_bottom : 1.0);
  gl_Position = vec4(p, 0.99999, 1.0);
}
)";

// From the horizon colour at the horizon's window row up to the zenith colour.
const char* const kSkyFs = R"(
uniform float u_horizon;  // window y of the horizon, pixels
uniform float u_span;     // pixels above it to the full zenith colour
uniform vec3 u_zenith;
out vec4 o_colour;
void main() {
  float t = smoothstep(0.0, 1.0, clamp((gl_FragCoord.y - u_horizon) / u_span, 0.0, 1.0));
  o_colour = vec4(mix(u_fog_colour, u_zenith, t), 1.0);
}
)";

const char* const kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_colour;
uniform mat4 u_view_proj;
out vec3 v_colour;
void main() {
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
  v_colour = a_colour;
}
)";

const char* const kLineFs = R"(
in vec3 v_colour;
out vec4 o_colour;
void main() { o_colour = vec4(v_colour, 1.0); }
)";

const char* const kIdFs = R"(
uniform uint u_id;
out uint o_id;
void main() { o_id = u_id; }
)";

}  // namespace

const ShaderSource kMeshShader{"mesh", kMeshVs, kMeshFs};
const ShaderSource kGroundShader{"ground", kGroundVs, kGroundFs};
const ShaderSource kCameraGroundShader{"camera ground", kGroundVs, kGroundFs,
                                       "#define ROBOT_CAMERA 1\n"};
const ShaderSource kSkyShader{"sky", kSkyVs, kSkyFs};
const ShaderSource kLineShader{"line", kLineVs, kLineFs};
const ShaderSource kMeshIdShader{"mesh id", kMeshVs, kIdFs};
const ShaderSource kGroundIdShader{"ground id", kGroundVs, kIdFs};

}  // namespace covsim::render
