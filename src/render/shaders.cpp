#include "render/shaders.hpp"

namespace covsim::render {
namespace {

const char* const kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
out vec3 v_normal;
out vec3 v_colour;
void main() {
  gl_Position = u_view_proj * (u_model * vec4(a_pos, 1.0));
  v_normal = u_normal_matrix * a_normal;
  v_colour = a_colour;
}
)";

const char* const kMeshFs = R"(#version 330 core
in vec3 v_normal;
in vec3 v_colour;
uniform vec3 u_colour;
uniform vec3 u_light_dir;
out vec4 o_colour;
void main() {
  float len = length(v_normal);
  vec3 n = len > 0.0 ? v_normal / len : vec3(0.0, 0.0, 1.0);
  // Half-Lambert: sides turned away from the light stay readable in the robots' cameras.
  float diffuse = 0.5 + 0.5 * dot(n, u_light_dir);
  o_colour = vec4(v_colour * u_colour * (0.30 + 0.70 * diffuse), 1.0);
}
)";

// A quad over `u_extent` (xmin, ymin, xmax, ymax) at z = 0 from the unit square.
const char* const kGroundVs = R"(#version 330 core
layout(location = 0) in vec2 a_unit;
uniform mat4 u_view_proj;
uniform vec4 u_extent;
out vec2 v_xy;
void main() {
  v_xy = mix(u_extent.xy, u_extent.zw, a_unit);
  gl_Position = u_view_proj * vec4(v_xy, 0.0, 1.0);
}
)";

// Inside D: the coverage image (row 0 = the top, y = ymax) or plain ground; outside: darker.
const char* const kGroundFs = R"(#version 330 core
in vec2 v_xy;
uniform vec4 u_domain;
uniform int u_textured;
uniform sampler2D u_texture;
uniform vec3 u_plain;
uniform vec3 u_outside;
out vec4 o_colour;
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
  o_colour = vec4(c, 1.0);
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

const char* const kLineFs = R"(#version 330 core
in vec3 v_colour;
out vec4 o_colour;
void main() { o_colour = vec4(v_colour, 1.0); }
)";

}  // namespace

const ShaderSource kMeshShader{"mesh", kMeshVs, kMeshFs};
const ShaderSource kGroundShader{"ground", kGroundVs, kGroundFs};
const ShaderSource kLineShader{"line", kLineVs, kLineFs};

}  // namespace covsim::render
