#include "render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include <Eigen/Geometry>

#include "core/sector.hpp"
#include "render/egl_context.hpp"
#include "render/gl_objects.hpp"

namespace covsim {

namespace {

using render::Buffer;
using render::EglContext;
using render::Framebuffer;
using render::Program;
using render::Renderbuffer;
using render::Shader;
using render::Texture;
using render::VertexArray;

constexpr int kMinSize = 16;
constexpr int kMaxSize = 8192;
constexpr double kPi = 3.14159265358979323846;

// Colours (linear RGB in [0, 1]) of what is not the scene's own.
const Eigen::Vector3f kSky(0.72f, 0.80f, 0.90f);     // camera background beyond the far plane
const Eigen::Vector3f kPlainGround(0.5f, 0.5f, 0.5f);  // D without a coverage image
const Eigen::Vector3f kOutside(0.22f, 0.22f, 0.22f);   // the ground plane outside D
const Eigen::Vector3f kFootprint(1.0f, 1.0f, 1.0f);
const Eigen::Vector3f kWaypoint(0.0f, 0.0f, 0.0f);

// ---------------------------------------------------------------------------------------------
// Validation

void check_size(const std::string& name, int v) {
  if (v < kMinSize || v > kMaxSize) {
    throw RenderError(name + " = " + std::to_string(v) + ": must be in [" + std::to_string(kMinSize) + ", " +
                      std::to_string(kMaxSize) + "]");
  }
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check_mesh(const std::string& name, const TriangleMesh& m) {
  const std::size_t nv = m.vertices.size();
  if (m.indices.size() % 3 != 0) {
    throw RenderError(name + ": " + std::to_string(m.indices.size()) + " indices, not a multiple of 3");
  }
  if (!m.normals.empty() && m.normals.size() != nv) {
    throw RenderError(name + ": " + std::to_string(m.normals.size()) + " normals for " + std::to_string(nv) +
                      " vertices");
  }
  if (!m.colours.empty() && m.colours.size() != nv) {
    throw RenderError(name + ": " + std::to_string(m.colours.size()) + " colours for " + std::to_string(nv) +
                      " vertices");
  }
  for (std::uint32_t i : m.indices) {
    if (i >= nv) {
      throw RenderError(name + ": index " + std::to_string(i) + " out of range (" + std::to_string(nv) +
                        " vertices)");
    }
  }
}

const RenderOptions& validated(const RenderOptions& o) {
  check_size("camera.width", o.camera.width);
  check_size("camera.height", o.camera.height);
  check_size("overview_width", o.overview_width);
  check_size("overview_height", o.overview_height);
  const CameraSpec& c = o.camera;
  if (!(c.near_plane > 0.0) || !std::isfinite(c.near_plane)) {
    throw RenderError("camera.near_plane = " + num(c.near_plane) + ": must be > 0");
  }
  if (!std::isfinite(c.mount_x) || !std::isfinite(c.mount_z)) {
    throw RenderError("camera mount (" + num(c.mount_x) + ", " + num(c.mount_z) + "): must be finite");
  }
  if (!(std::abs(c.pitch) < kPi / 2)) {
    throw RenderError("camera.pitch = " + num(c.pitch) + ": must be in (-pi/2, pi/2)");
  }
  if (o.device && *o.device < 0) {
    throw RenderError("device = " + std::to_string(*o.device) + ": an EGL device index is >= 0");
  }
  check_mesh("robot_mesh", o.robot_mesh);
  check_mesh("obstacle_mesh", o.obstacle_mesh);
  return o;
}

void check_scene(const RenderScene& s, double near_plane) {
  const Domain& d = s.domain;
  if (!(d.xmax > d.xmin) || !(d.ymax > d.ymin) || !std::isfinite(d.width()) || !std::isfinite(d.height())) {
    throw RenderError("domain [" + num(d.xmin) + ", " + num(d.xmax) + "] x [" + num(d.ymin) + ", " + num(d.ymax) +
                      "]: empty");
  }
  if (!(s.sensing.alpha > 0.0 && s.sensing.alpha < kPi / 2)) {
    throw RenderError("sensing.alpha = " + num(s.sensing.alpha) + ": the camera needs a half-angle in (0, pi/2)");
  }
  if (!(s.sensing.R > near_plane) || !std::isfinite(s.sensing.R)) {
    throw RenderError("sensing.R = " + num(s.sensing.R) + ": the camera's far plane must lie beyond camera.near_plane = " +
                      num(near_plane));
  }
}

// ---------------------------------------------------------------------------------------------
// Built-in meshes, for options that leave a mesh empty

void add_prism(TriangleMesh& m, int sides, float r, float z0, float z1, const Eigen::Vector3f& colour) {
  auto add = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    m.vertices.push_back(p);
    m.normals.push_back(n);
    m.colours.push_back(colour);
    return static_cast<std::uint32_t>(m.vertices.size() - 1);
  };
  const double step = 2 * kPi / sides;
  for (int k = 0; k < sides; ++k) {
    const double a0 = k * step, a1 = (k + 1) * step;
    const Eigen::Vector3f p0(r * static_cast<float>(std::cos(a0)), r * static_cast<float>(std::sin(a0)), 0.0f);
    const Eigen::Vector3f p1(r * static_cast<float>(std::cos(a1)), r * static_cast<float>(std::sin(a1)), 0.0f);
    const Eigen::Vector3f n0(p0.x() / r, p0.y() / r, 0.0f), n1(p1.x() / r, p1.y() / r, 0.0f);
    const Eigen::Vector3f lo(0, 0, z0), hi(0, 0, z1);
    const std::uint32_t a = add(p0 + lo, n0), b = add(p1 + lo, n1), c = add(p1 + hi, n1), e = add(p0 + hi, n0);
    m.indices.insert(m.indices.end(), {a, b, c, a, c, e});
    const std::uint32_t t0 = add(hi, {0, 0, 1}), t1 = add(p0 + hi, {0, 0, 1}), t2 = add(p1 + hi, {0, 0, 1});
    m.indices.insert(m.indices.end(), {t0, t1, t2});
    const std::uint32_t b0 = add(lo, {0, 0, -1}), b1 = add(p1 + lo, {0, 0, -1}), b2 = add(p0 + lo, {0, 0, -1});
    m.indices.insert(m.indices.end(), {b0, b1, b2});
  }
}

void add_box(TriangleMesh& m, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Eigen::Vector3f& colour) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = side == 0 ? -1.0f : 1.0f;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p;
        p[axis] = side == 0 ? lo[axis] : hi[axis];
        p[u] = (k == 1 || k == 2) ? hi[u] : lo[u];
        p[v] = (k >= 2) ? hi[v] : lo[v];
        m.vertices.push_back(p);
        m.normals.push_back(n);
        m.colours.push_back(colour);
      }
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  }
}

TriangleMesh default_obstacle_mesh() {
  TriangleMesh m;
  add_prism(m, 32, 1.0f, 0.0f, 1.0f, {0.55f, 0.47f, 0.38f});
  return m;
}

TriangleMesh default_robot_mesh() {
  TriangleMesh m;
  add_prism(m, 24, 0.40f, 0.05f, 0.30f, {0.8f, 0.8f, 0.8f});
  add_box(m, {0.24f, -0.07f, 0.30f}, {0.36f, 0.07f, 0.40f}, {0.05f, 0.05f, 0.05f});
  return m;
}

// ---------------------------------------------------------------------------------------------
// Shaders

const char* kMeshVs = R"(#version 330 core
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

const char* kMeshFs = R"(#version 330 core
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
const char* kGroundVs = R"(#version 330 core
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
const char* kGroundFs = R"(#version 330 core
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

const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_colour;
uniform mat4 u_view_proj;
out vec3 v_colour;
void main() {
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
  v_colour = a_colour;
}
)";

const char* kLineFs = R"(#version 330 core
in vec3 v_colour;
out vec4 o_colour;
void main() { o_colour = vec4(v_colour, 1.0); }
)";

void compile(const Shader& s, const char* src, const char* what) {
  glShaderSource(s.id(), 1, &src, nullptr);
  glCompileShader(s.id());
  GLint ok = 0;
  glGetShaderiv(s.id(), GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s.id(), sizeof log, nullptr, log);
    throw RenderError(std::string("compiling the ") + what + " shader: " + log);
  }
}

void build_program(const Program& p, const char* vs, const char* fs, const char* what) {
  Shader v(GL_VERTEX_SHADER), f(GL_FRAGMENT_SHADER);
  compile(v, vs, what);
  compile(f, fs, what);
  glAttachShader(p.id(), v.id());
  glAttachShader(p.id(), f.id());
  glLinkProgram(p.id());
  GLint ok = 0;
  glGetProgramiv(p.id(), GL_LINK_STATUS, &ok);
  glDetachShader(p.id(), v.id());
  glDetachShader(p.id(), f.id());
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(p.id(), sizeof log, nullptr, log);
    throw RenderError(std::string("linking the ") + what + " shader: " + log);
  }
}

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    std::ostringstream s;
    s << "OpenGL error 0x" << std::hex << e << " in " << where;
    while (glGetError() != GL_NO_ERROR) {
    }
    throw RenderError(s.str());
  }
}

// ---------------------------------------------------------------------------------------------
// GPU-side pieces

struct GpuMesh {
  VertexArray vao;
  Buffer vbo;
  Buffer ebo;
  GLsizei count = 0;
  float top = 0.0f;  ///< highest z of the mesh

  explicit GpuMesh(const TriangleMesh& m) {
    const std::size_t nv = m.vertices.size();
    std::vector<Eigen::Vector3f> normals = m.normals;
    if (normals.empty()) {  // area-weighted vertex normals
      normals.assign(nv, Eigen::Vector3f::Zero());
      for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const std::uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
        const Eigen::Vector3f n = (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]);
        normals[a] += n;
        normals[b] += n;
        normals[c] += n;
      }
    }
    std::vector<float> data;
    data.reserve(nv * 9);
    for (std::size_t i = 0; i < nv; ++i) {
      const Eigen::Vector3f c = m.colours.empty() ? Eigen::Vector3f(1, 1, 1) : m.colours[i];
      const Eigen::Vector3f& n = normals[i];
      for (const Eigen::Vector3f* v : {&m.vertices[i], &n, &c}) {
        data.insert(data.end(), {v->x(), v->y(), v->z()});
      }
      top = i == 0 ? m.vertices[i].z() : std::max(top, m.vertices[i].z());
    }
    count = static_cast<GLsizei>(m.indices.size());
    glBindVertexArray(vao.id());
    glBindBuffer(GL_ARRAY_BUFFER, vbo.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo.id());
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                 m.indices.data(), GL_STATIC_DRAW);
    const auto stride = static_cast<GLsizei>(9 * sizeof(float));
    for (GLuint k = 0; k < 3; ++k) {
      glEnableVertexAttribArray(k);
      glVertexAttribPointer(k, 3, GL_FLOAT, GL_FALSE, stride,
                            reinterpret_cast<const void*>(static_cast<std::uintptr_t>(k * 3 * sizeof(float))));
    }
    glBindVertexArray(0);
  }
};

/// Colour (RGBA8) and depth (24 bit) renderbuffers of one size behind one framebuffer.
struct Target {
  int width = 0;
  int height = 0;
  Framebuffer fbo;
  Renderbuffer colour;
  Renderbuffer depth;

  Target(int w, int h, const char* what) : width(w), height(h) {
    glBindRenderbuffer(GL_RENDERBUFFER, colour.id());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, depth.id());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth.id());
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      std::ostringstream s;
      s << what << " framebuffer " << w << " x " << h << " incomplete (status 0x" << std::hex << status << ")";
      throw RenderError(s.str());
    }
  }
};

Eigen::Matrix4f to_float(const Eigen::Matrix4d& m) { return m.cast<float>(); }

/// Translation to (x, y, 0), yaw theta about z, then scale (sx, sy, sz).
Eigen::Matrix4d model_matrix(double x, double y, double theta, double sx, double sy, double sz) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  const double c = std::cos(theta), s = std::sin(theta);
  m(0, 0) = c * sx;
  m(0, 1) = -s * sy;
  m(1, 0) = s * sx;
  m(1, 1) = c * sy;
  m(2, 2) = sz;
  m(0, 3) = x;
  m(1, 3) = y;
  return m;
}

const Eigen::Vector3f& palette(std::size_t i) {
  static const Eigen::Vector3f kPalette[4] = {
      {0.12f, 0.47f, 0.71f}, {0.84f, 0.15f, 0.16f}, {0.17f, 0.63f, 0.17f}, {1.00f, 0.50f, 0.05f}};
  return kPalette[i % 4];
}

}  // namespace

// -----------------------------------------------------------------------------------------------

struct Renderer::Impl {
  RenderOptions opt;
  EglContext egl;

  Program mesh_prog, ground_prog, line_prog;
  struct {
    GLint view_proj, model, normal_matrix, colour, light_dir;
  } mu{};
  struct {
    GLint view_proj, extent, domain, textured, texture, plain, outside;
  } gu{};
  GLint lu_view_proj = -1;

  GpuMesh robot;
  GpuMesh obstacle;
  VertexArray ground_vao;
  Buffer ground_vbo;
  VertexArray line_vao;
  Buffer line_vbo;
  std::size_t line_capacity = 0;  ///< bytes allocated in line_vbo
  std::vector<float> lines;      ///< x y z r g b per vertex, triangles

  Target camera_target;
  Target overview_target;
  std::map<std::pair<int, int>, Texture> textures;  ///< one per ground-image size
  GLint max_texture = 0;

  std::vector<std::uint8_t> pixels;  ///< readback scratch, bottom row first
  std::vector<float> depths;

  explicit Impl(const RenderOptions& o)
      : opt(validated(o)),
        egl(o.device),
        robot(o.robot_mesh.indices.empty() ? default_robot_mesh() : o.robot_mesh),
        obstacle(o.obstacle_mesh.indices.empty() ? default_obstacle_mesh() : o.obstacle_mesh),
        camera_target(o.camera.width, o.camera.height, "camera"),
        overview_target(o.overview_width, o.overview_height, "overview") {
    // The meshes are on the GPU: drop the copies.
    opt.robot_mesh = {};
    opt.obstacle_mesh = {};

    build_program(mesh_prog, kMeshVs, kMeshFs, "mesh");
    build_program(ground_prog, kGroundVs, kGroundFs, "ground");
    build_program(line_prog, kLineVs, kLineFs, "line");
    mu = {glGetUniformLocation(mesh_prog.id(), "u_view_proj"), glGetUniformLocation(mesh_prog.id(), "u_model"),
          glGetUniformLocation(mesh_prog.id(), "u_normal_matrix"), glGetUniformLocation(mesh_prog.id(), "u_colour"),
          glGetUniformLocation(mesh_prog.id(), "u_light_dir")};
    gu = {glGetUniformLocation(ground_prog.id(), "u_view_proj"), glGetUniformLocation(ground_prog.id(), "u_extent"),
          glGetUniformLocation(ground_prog.id(), "u_domain"),    glGetUniformLocation(ground_prog.id(), "u_textured"),
          glGetUniformLocation(ground_prog.id(), "u_texture"),   glGetUniformLocation(ground_prog.id(), "u_plain"),
          glGetUniformLocation(ground_prog.id(), "u_outside")};
    lu_view_proj = glGetUniformLocation(line_prog.id(), "u_view_proj");

    glUseProgram(mesh_prog.id());
    const Eigen::Vector3f light = Eigen::Vector3f(0.40f, 0.30f, 0.85f).normalized();
    glUniform3f(mu.light_dir, light.x(), light.y(), light.z());
    glUseProgram(ground_prog.id());
    glUniform1i(gu.texture, 0);
    glUniform3f(gu.plain, kPlainGround.x(), kPlainGround.y(), kPlainGround.z());
    glUniform3f(gu.outside, kOutside.x(), kOutside.y(), kOutside.z());
    glUseProgram(0);

    const float unit[] = {0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1};
    glBindVertexArray(ground_vao.id());
    glBindBuffer(GL_ARRAY_BUFFER, ground_vbo.id());
    glBufferData(GL_ARRAY_BUFFER, sizeof unit, unit, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);

    glBindVertexArray(line_vao.id());
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo.id());
    line_capacity = 64 * 1024;
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(line_capacity), nullptr, GL_DYNAMIC_DRAW);
    const auto stride = static_cast<GLsizei>(6 * sizeof(float));
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(3 * sizeof(float)));
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);

    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DITHER);
    check_gl("renderer set-up");
  }

  ~Impl() {
    // The GL objects below are deleted after this body, while the context is still alive.
    try {
      egl.make_current();
    } catch (...) {
    }
  }

  /// Binds the texture of `img`, uploading its pixels.
  void bind_ground(const BgrImage& img, const char* what) {
    if (img.width < 1 || img.height < 1 || img.width > max_texture || img.height > max_texture) {
      throw RenderError(std::string(what) + ": " + std::to_string(img.width) + " x " + std::to_string(img.height) +
                        " cells, must be in [1, " + std::to_string(max_texture) + "] each way");
    }
    if (img.pixels.size() != img.value_count()) {
      throw RenderError(std::string(what) + ": " + std::to_string(img.width) + " x " + std::to_string(img.height) +
                        " cells need " + std::to_string(img.value_count()) + " bytes, got " +
                        std::to_string(img.pixels.size()));
    }
    const auto key = std::make_pair(img.width, img.height);
    auto it = textures.find(key);
    glActiveTexture(GL_TEXTURE0);
    if (it == textures.end()) {
      if (textures.size() >= 8) textures.clear();  // sizes come and go: keep a handful
      it = textures.emplace(key, Texture()).first;
      glBindTexture(GL_TEXTURE_2D, it->second.id());
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, img.width, img.height, 0, GL_BGR, GL_UNSIGNED_BYTE, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    } else {
      glBindTexture(GL_TEXTURE_2D, it->second.id());
    }
    // Row 0 of the image (the top of D) goes to t = 0; the shader samples t = (ymax - y) / H.
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, img.width, img.height, GL_BGR, GL_UNSIGNED_BYTE, img.pixels.data());
  }

  /// The ground plane, showing `img` over D (plain ground when null).
  void draw_ground(const RenderScene& s, const Eigen::Matrix4f& vp, const BgrImage* img, const char* what) {
    const bool textured = img != nullptr;
    if (textured) bind_ground(*img, what);
    const Domain& d = s.domain;
    const double pad = std::hypot(d.width(), d.height()) + 4 * s.sensing.R + 10.0;
    glUseProgram(ground_prog.id());
    glUniformMatrix4fv(gu.view_proj, 1, GL_FALSE, vp.data());
    glUniform4f(gu.extent, static_cast<float>(d.xmin - pad), static_cast<float>(d.ymin - pad),
                static_cast<float>(d.xmax + pad), static_cast<float>(d.ymax + pad));
    glUniform4f(gu.domain, static_cast<float>(d.xmin), static_cast<float>(d.ymin), static_cast<float>(d.xmax),
                static_cast<float>(d.ymax));
    glUniform1i(gu.textured, textured ? 1 : 0);
    glBindVertexArray(ground_vao.id());
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }

  void draw_mesh(const GpuMesh& m, const Eigen::Matrix4d& model, const Eigen::Vector3f& colour) {
    const Eigen::Matrix4f mf = to_float(model);
    const Eigen::Matrix3f nm = model.topLeftCorner<3, 3>().inverse().transpose().cast<float>();
    glUniformMatrix4fv(mu.model, 1, GL_FALSE, mf.data());
    glUniformMatrix3fv(mu.normal_matrix, 1, GL_FALSE, nm.data());
    glUniform3f(mu.colour, colour.x(), colour.y(), colour.z());
    glBindVertexArray(m.vao.id());
    glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
  }

  /// Obstacles, and every robot but `skip`.
  void draw_objects(const RenderScene& s, const Eigen::Matrix4f& vp, std::size_t skip) {
    glUseProgram(mesh_prog.id());
    glUniformMatrix4fv(mu.view_proj, 1, GL_FALSE, vp.data());
    for (const Obstacle& o : s.obstacles) {
      draw_mesh(obstacle, model_matrix(o.centre.x(), o.centre.y(), 0.0, o.radius, o.radius, o.height),
                Eigen::Vector3f(1, 1, 1));
    }
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      if (i == skip) continue;
      const Pose& p = s.robots[i];
      const Eigen::Vector3f& c = i < s.robot_colours.size() ? s.robot_colours[i] : palette(i);
      draw_mesh(robot, model_matrix(p.x, p.y, p.theta, 1, 1, 1), c);
    }
  }

  /// A segment a-b as a quad of half-width hw at height z, with square caps.
  void add_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double hw, double z, const Eigen::Vector3f& c) {
    const Eigen::Vector2d ab = b - a;
    const double len = ab.norm();
    if (!(len > 0.0)) return;
    const Eigen::Vector2d d = ab / len * hw, n(-d.y(), d.x());
    const Eigen::Vector2d p0 = a - d - n, p1 = b + d - n, p2 = b + d + n, p3 = a - d + n;
    for (const Eigen::Vector2d* p : {&p0, &p1, &p2, &p0, &p2, &p3}) {
      lines.insert(lines.end(), {static_cast<float>(p->x()), static_cast<float>(p->y()), static_cast<float>(z), c.x(),
                                 c.y(), c.z()});
    }
  }

  void draw_lines(const Eigen::Matrix4f& vp) {
    if (lines.empty()) return;
    const std::size_t bytes = lines.size() * sizeof(float);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo.id());
    if (bytes > line_capacity) {
      line_capacity = std::max(bytes, 2 * line_capacity);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(line_capacity), nullptr, GL_DYNAMIC_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), lines.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glUseProgram(line_prog.id());
    glUniformMatrix4fv(lu_view_proj, 1, GL_FALSE, vp.data());
    glBindVertexArray(line_vao.id());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(lines.size() / 6));
  }

  void begin(const Target& t, const Eigen::Vector3f& clear) {
    egl.make_current();
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo.id());
    glViewport(0, 0, t.width, t.height);
    glClearColor(clear.x(), clear.y(), clear.z(), 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }

  void read_colour(const Target& t, BgrImage& out) {
    const std::size_t row = static_cast<std::size_t>(t.width) * 3;
    const std::size_t h = static_cast<std::size_t>(t.height);
    pixels.resize(row * h);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo.id());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, t.width, t.height, GL_BGR, GL_UNSIGNED_BYTE, pixels.data());
    out.width = t.width;
    out.height = t.height;
    out.pixels.resize(row * h);
    for (std::size_t y = 0; y < h; ++y) {
      std::copy_n(pixels.begin() + static_cast<std::ptrdiff_t>((h - 1 - y) * row), row,
                  out.pixels.begin() + static_cast<std::ptrdiff_t>(y * row));
    }
  }

  void read_depth(const Target& t, double near, double far, DepthImage& out) {
    const std::size_t w = static_cast<std::size_t>(t.width), h = static_cast<std::size_t>(t.height);
    depths.resize(w * h);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo.id());
    glReadPixels(0, 0, t.width, t.height, GL_DEPTH_COMPONENT, GL_FLOAT, depths.data());
    out.width = t.width;
    out.height = t.height;
    out.pixels.resize(w * h);
    const double nf = near * far, span = far - near;
    for (std::size_t y = 0; y < h; ++y) {
      const float* src = depths.data() + (h - 1 - y) * w;
      float* dst = out.pixels.data() + y * w;
      for (std::size_t x = 0; x < w; ++x) {
        const double d = src[x];
        dst[x] = d >= 1.0 ? 0.0f : static_cast<float>(nf / (far - d * span));
      }
    }
  }
};

Renderer::Renderer(const RenderOptions& opt) : impl_(std::make_unique<Impl>(opt)) {}

Renderer::~Renderer() = default;

const std::string& Renderer::device() const { return impl_->egl.device(); }
const std::string& Renderer::gl_renderer() const { return impl_->egl.gl_renderer(); }

void Renderer::robot_camera(const RenderScene& scene, std::size_t i, BgrImage& colour, DepthImage* depth) {
  Impl& m = *impl_;
  if (i >= scene.robots.size()) {
    throw RenderError("robot_camera: robot " + std::to_string(i) + " of " + std::to_string(scene.robots.size()));
  }
  const CameraSpec& cam = m.opt.camera;
  check_scene(scene, cam.near_plane);
  const Pose& p = scene.robots[i];
  const double near = cam.near_plane, far = scene.sensing.R;

  // Camera frame: forward f (heading, pitched down by `pitch`), left l, up u = f x l.
  const double ct = std::cos(p.theta), st = std::sin(p.theta), cp = std::cos(cam.pitch), sp = std::sin(cam.pitch);
  const Eigen::Vector3d f(ct * cp, st * cp, -sp), l(-st, ct, 0.0);
  const Eigen::Vector3d u = f.cross(l);
  const Eigen::Vector3d eye(p.x + cam.mount_x * ct, p.y + cam.mount_x * st, cam.mount_z);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = -l.transpose();  // eye x: right
  view.block<1, 3>(1, 0) = u.transpose();   // eye y: up
  view.block<1, 3>(2, 0) = -f.transpose();  // eye z: backwards
  view.block<3, 1>(0, 3) = -view.topLeftCorner<3, 3>() * eye;

  // Horizontal field of view 2 alpha; the vertical one follows from the aspect.
  const double t = std::tan(scene.sensing.alpha);
  const double aspect = static_cast<double>(cam.width) / cam.height;
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  proj(0, 0) = 1.0 / t;
  proj(1, 1) = aspect / t;
  proj(2, 2) = -(far + near) / (far - near);
  proj(2, 3) = -2.0 * far * near / (far - near);
  proj(3, 2) = -1.0;
  const Eigen::Matrix4f vp = to_float(proj * view);

  const BgrImage* ground = scene.overview_ground;
  const char* what = "overview_ground";
  if (i < scene.robot_ground.size() && scene.robot_ground[i] != nullptr) {
    ground = scene.robot_ground[i];
    what = "robot_ground";
  }

  m.begin(m.camera_target, kSky);
  m.draw_ground(scene, vp, ground, what);
  m.draw_objects(scene, vp, i);  // the robot's own body would block its camera
  m.read_colour(m.camera_target, colour);
  if (depth != nullptr) m.read_depth(m.camera_target, near, far, *depth);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("robot_camera");
}

void Renderer::overview(const RenderScene& scene, BgrImage& colour) {
  Impl& m = *impl_;
  check_scene(scene, m.opt.camera.near_plane);
  const Domain& d = scene.domain;
  const Target& tgt = m.overview_target;

  // D plus a small margin, widened one way so that pixels stay square.
  const double margin = 0.04 * std::max(d.width(), d.height());
  double hx = d.width() / 2 + margin, hy = d.height() / 2 + margin;
  const double aspect = static_cast<double>(tgt.width) / tgt.height;
  if (hx / hy < aspect) hx = hy * aspect;
  else hy = hx / aspect;
  const double cx = (d.xmin + d.xmax) / 2, cy = (d.ymin + d.ymax) / 2;
  double ztop = std::max(10.0, static_cast<double>(m.robot.top) + 1.0);
  for (const Obstacle& o : scene.obstacles) ztop = std::max(ztop, o.height + 1.0);
  const double zlo = -1.0;
  Eigen::Matrix4d proj = Eigen::Matrix4d::Identity();
  proj(0, 0) = 1.0 / hx;
  proj(0, 3) = -cx / hx;
  proj(1, 1) = 1.0 / hy;
  proj(1, 3) = -cy / hy;
  proj(2, 2) = -2.0 / (ztop - zlo);  // higher is nearer
  proj(2, 3) = 1.0 + 2.0 * zlo / (ztop - zlo);
  const Eigen::Matrix4f vp = to_float(proj);

  // Footprint outlines (arc and two edges) and waypoints (circle and cross), a few pixels wide.
  const double mpp = 2.0 * hx / tgt.width;
  const double hw = mpp * std::max(1.0, std::round(std::min(tgt.width, tgt.height) / 250.0));
  m.lines.clear();
  const double R = scene.sensing.R, a = scene.sensing.alpha;
  const int arc_segments = std::clamp(static_cast<int>(std::ceil(2 * a * R / (4 * mpp))), 8, 128);
  for (const Pose& p : scene.robots) {
    const std::vector<Eigen::Vector2d> outline = sector_outline(scene.sensing, p, arc_segments);
    for (std::size_t k = 0; k < outline.size(); ++k) {
      m.add_segment(outline[k], outline[(k + 1) % outline.size()], hw, 0.02, kFootprint);
    }
  }
  const double wr = std::max(5.0 * mpp, 0.25);
  for (const Eigen::Vector2d& w : scene.waypoints) {
    constexpr int kCircle = 16;
    for (int k = 0; k < kCircle; ++k) {
      const double a0 = 2 * kPi * k / kCircle, a1 = 2 * kPi * (k + 1) / kCircle;
      m.add_segment(w + wr * Eigen::Vector2d(std::cos(a0), std::sin(a0)),
                    w + wr * Eigen::Vector2d(std::cos(a1), std::sin(a1)), hw * 0.75, 0.03, kWaypoint);
    }
    const double cr = wr * 0.7;
    m.add_segment(w + Eigen::Vector2d(-cr, -cr), w + Eigen::Vector2d(cr, cr), hw * 0.75, 0.03, kWaypoint);
    m.add_segment(w + Eigen::Vector2d(-cr, cr), w + Eigen::Vector2d(cr, -cr), hw * 0.75, 0.03, kWaypoint);
  }

  m.begin(tgt, kOutside);
  m.draw_ground(scene, vp, scene.overview_ground, "overview_ground");
  m.draw_objects(scene, vp, scene.robots.size());
  m.draw_lines(vp);
  m.read_colour(tgt, colour);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("overview");
}

}  // namespace covsim
