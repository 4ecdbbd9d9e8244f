#include "covsim/render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "covsim/core/sector.hpp"
#include "covsim/render/builtin_meshes.hpp"
#include "covsim/render/camera_math.hpp"
#include "covsim/render/egl_context.hpp"
#include "covsim/render/gl_objects.hpp"
#include "covsim/render/shaders.hpp"

namespace covsim {

namespace {

using render::Buffer;
using render::EglContext;
using render::Framebuffer;
using render::GroundLines;
using render::Program;
using render::Renderbuffer;
using render::Shader;
using render::Texture;
using render::VertexArray;

constexpr int kMinSize = 16;
constexpr int kMaxSize = 8192;
constexpr int kMaxSamples = 16;

// Colours (linear RGB in [0, 1]) of what is not the scene's own.
const Eigen::Vector3f kHorizon(0.80f, 0.85f, 0.90f);  // the sky low down, and the haze
const Eigen::Vector3f kZenith(0.40f, 0.58f, 0.84f);
const Eigen::Vector3f kPlainGround(0.5f, 0.5f, 0.5f);  // D without a coverage image
const Eigen::Vector3f kOutside(0.22f, 0.22f, 0.22f);   // the ground plane outside D
const Eigen::Vector3f kFootprint(1.0f, 1.0f, 1.0f);
const Eigen::Vector3f kWaypoint(0.0f, 0.0f, 0.0f);

// ---------------------------------------------------------------------------------------------
// Validation

void check_size(const std::string& name, int v) {
  if (v < kMinSize || v > kMaxSize) {
    throw RenderError(name + " = " + std::to_string(v) + ": must be in [" +
                      std::to_string(kMinSize) + ", " + std::to_string(kMaxSize) + "]");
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
    throw RenderError(name + ": " + std::to_string(m.indices.size()) +
                      " indices, not a multiple of 3");
  }
  if (!m.normals.empty() && m.normals.size() != nv) {
    throw RenderError(name + ": " + std::to_string(m.normals.size()) + " normals for " +
                      std::to_string(nv) + " vertices");
  }
  if (!m.colours.empty() && m.colours.size() != nv) {
    throw RenderError(name + ": " + std::to_string(m.colours.size()) + " colours for " +
                      std::to_string(nv) + " vertices");
  }
  for (std::uint32_t i : m.indices) {
    if (i >= nv) {
      throw RenderError(name + ": index " + std::to_string(i) + " out of range (" +
                        std::to_string(nv) + " vertices)");
    }
  }
}

const RenderOptions& validated(const RenderOptions& o) {
  check_size("camera.width", o.camera.width);
  check_size("camera.height", o.camera.height);
  check_size("overview_width", o.overview_width);
  check_size("overview_height", o.overview_height);
  if (o.samples < 0 || o.samples > kMaxSamples) {
    throw RenderError("samples = " + std::to_string(o.samples) + ": must be in [0, " +
                      std::to_string(kMaxSamples) + "] (0: by device, 1: no multisampling)");
  }
  const CameraSpec& c = o.camera;
  if (!(c.near_plane > 0.0) || !std::isfinite(c.near_plane)) {
    throw RenderError("camera.near_plane = " + num(c.near_plane) + ": must be > 0");
  }
  if (!std::isfinite(c.mount_x) || !std::isfinite(c.mount_z)) {
    throw RenderError("camera mount (" + num(c.mount_x) + ", " + num(c.mount_z) +
                      "): must be finite");
  }
  if (!(std::abs(c.pitch) < kPi / 2)) {
    throw RenderError("camera.pitch = " + num(c.pitch) + ": must be in (-pi/2, pi/2)");
  }
  if (o.device && *o.device < 0) {
    throw RenderError("device = " + std::to_string(*o.device) + ": an EGL device index is >= 0");
  }
  check_mesh("robot_mesh", o.robot_mesh);
  if (!(o.robot_radius >= 0.0) || !std::isfinite(o.robot_radius)) {
    throw RenderError("robot_radius = " + num(o.robot_radius) + ": must be >= 0 and finite");
  }
  check_mesh("obstacle_mesh", o.obstacle_mesh);
  return o;
}

void check_scene(const RenderScene& s, double near_plane) {
  const Domain& d = s.domain;
  if (!(d.xmax > d.xmin) || !(d.ymax > d.ymin) || !std::isfinite(d.width()) ||
      !std::isfinite(d.height())) {
    throw RenderError("domain [" + num(d.xmin) + ", " + num(d.xmax) + "] x [" + num(d.ymin) + ", " +
                      num(d.ymax) + "]: empty");
  }
  if (!(s.sensing.alpha > 0.0 && s.sensing.alpha < kPi / 2)) {
    throw RenderError("sensing.alpha = " + num(s.sensing.alpha) +
                      ": the camera needs a half-angle in (0, pi/2)");
  }
  if (!(s.sensing.R > near_plane) || !std::isfinite(s.sensing.R)) {
    throw RenderError("sensing.R = " + num(s.sensing.R) +
                      ": the sensing range must lie beyond camera.near_plane = " + num(near_plane));
  }
}

// ---------------------------------------------------------------------------------------------
// GL helpers

void compile(const Shader& s, std::initializer_list<const char*> parts, const char* what) {
  glShaderSource(s.id(), static_cast<GLsizei>(parts.size()), parts.begin(), nullptr);
  glCompileShader(s.id());
  GLint ok = 0;
  glGetShaderiv(s.id(), GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s.id(), sizeof log, nullptr, log);
    throw RenderError(std::string("compiling the ") + what + " shader: " + log);
  }
}

void build_program(const Program& p, const render::ShaderSource& src) {
  Shader v(GL_VERTEX_SHADER), f(GL_FRAGMENT_SHADER);
  compile(v, {src.vertex}, src.name);
  compile(f, {render::kFragmentPrelude, src.defines, src.fragment}, src.name);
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
    throw RenderError(std::string("linking the ") + src.name + " shader: " + log);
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

/// Each triangle corner's normal where the mesh gives none: the area-weighted normals of the
/// triangles around its vertex that meet the corner's own at less than 40 degrees, so that a
/// cylinder's side shades smoothly and its rims stay sharp.
std::vector<Eigen::Vector3f> crease_normals(const TriangleMesh& m) {
  const std::size_t nt = m.indices.size() / 3;
  std::vector<Eigen::Vector3f> face(nt);
  std::vector<std::vector<std::size_t>> around(m.vertices.size());
  for (std::size_t t = 0; t < nt; ++t) {
    const Eigen::Vector3f& a = m.vertices[m.indices[3 * t]];
    face[t] = (m.vertices[m.indices[3 * t + 1]] - a).cross(m.vertices[m.indices[3 * t + 2]] - a);
    for (std::size_t k = 0; k < 3; ++k) around[m.indices[3 * t + k]].push_back(t);
  }
  const float cos_crease = std::cos(40.0f * static_cast<float>(kPi) / 180.0f);
  std::vector<Eigen::Vector3f> corner(m.indices.size(), Eigen::Vector3f::Zero());
  for (std::size_t t = 0; t < nt; ++t) {
    const Eigen::Vector3f own = face[t].normalized();
    for (std::size_t k = 0; k < 3; ++k) {
      for (std::size_t u : around[m.indices[3 * t + k]]) {
        if (face[u].normalized().dot(own) >= cos_crease) corner[3 * t + k] += face[u];
      }
    }
  }
  return corner;
}

/// A mesh as one vertex per triangle corner (position, normal, colour), drawn as arrays.
struct GpuMesh {
  VertexArray vao;
  Buffer vbo;
  GLsizei count = 0;
  float top = 0.0f;    ///< highest z of the mesh
  float reach = 0.0f;  ///< largest distance of a vertex from the z axis

  explicit GpuMesh(const TriangleMesh& m) {
    const std::vector<Eigen::Vector3f> creased =
        m.normals.empty() ? crease_normals(m) : std::vector<Eigen::Vector3f>{};
    std::vector<float> data;
    data.reserve(m.indices.size() * 9);
    for (std::size_t k = 0; k < m.indices.size(); ++k) {
      const std::uint32_t i = m.indices[k];
      const Eigen::Vector3f c = m.colours.empty() ? Eigen::Vector3f(1, 1, 1) : m.colours[i];
      const Eigen::Vector3f& n = creased.empty() ? m.normals[i] : creased[k];
      for (const Eigen::Vector3f* v : {&m.vertices[i], &n, &c}) {
        data.insert(data.end(), {v->x(), v->y(), v->z()});
      }
    }
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      top = i == 0 ? m.vertices[i].z() : std::max(top, m.vertices[i].z());
      reach = std::max(reach, std::hypot(m.vertices[i].x(), m.vertices[i].y()));
    }
    count = static_cast<GLsizei>(m.indices.size());
    glBindVertexArray(vao.id());
    glBindBuffer(GL_ARRAY_BUFFER, vbo.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(),
                 GL_STATIC_DRAW);
    const auto stride = static_cast<GLsizei>(9 * sizeof(float));
    for (GLuint k = 0; k < 3; ++k) {
      glEnableVertexAttribArray(k);
      glVertexAttribPointer(
          k, 3, GL_FLOAT, GL_FALSE, stride,
          reinterpret_cast<const void*>(static_cast<std::uintptr_t>(k * 3 * sizeof(float))));
    }
    glBindVertexArray(0);
  }
};

/// A colour renderbuffer of `format` and a 24-bit depth renderbuffer of one size and sample
/// count behind one framebuffer.
struct Target {
  int width = 0;
  int height = 0;
  int samples = 1;  ///< as the renderbuffers got it
  Framebuffer fbo;
  Renderbuffer colour;
  Renderbuffer depth;

  Target(int w, int h, GLenum format, int n, const char* what) : width(w), height(h) {
    auto storage = [&](const Renderbuffer& rb, GLenum f) {
      glBindRenderbuffer(GL_RENDERBUFFER, rb.id());
      if (n > 1)
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, n, f, w, h);
      else
        glRenderbufferStorage(GL_RENDERBUFFER, f, w, h);
    };
    storage(colour, format);
    storage(depth, GL_DEPTH_COMPONENT24);
    GLint got = 0;
    glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
    samples = std::max(1, static_cast<int>(got));
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth.id());
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      std::ostringstream s;
      s << what << " framebuffer " << w << " x " << h << " (" << n
        << " samples) incomplete (status 0x" << std::hex << status << ")";
      throw RenderError(s.str());
    }
  }
};

/// Where a colour view is drawn: into `ms` when multisampling, then resolved into `single`,
/// which is read back; without multisampling straight into `single`.
struct Canvas {
  Target single;
  std::optional<Target> ms;

  Canvas(int w, int h, int samples, const char* what) : single(w, h, GL_RGBA8, 1, what) {
    if (samples > 1) ms.emplace(w, h, GL_RGBA8, samples, what);
  }
  const Target& draw() const { return ms ? *ms : single; }
  int samples() const { return ms ? ms->samples : 1; }
  void resolve() const {
    if (!ms) return;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, ms->fbo.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, single.fbo.id());
    glBlitFramebuffer(0, 0, single.width, single.height, 0, 0, single.width, single.height,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
};

/// The uniforms of kFragmentPrelude in one program.
struct ShadingUniforms {
  GLint light_dir = -1, depth_row = -1, fog_far = -1, fog_colour = -1;

  explicit ShadingUniforms(const Program& p)
      : light_dir(glGetUniformLocation(p.id(), "u_light_dir")),
        depth_row(glGetUniformLocation(p.id(), "u_depth_row")),
        fog_far(glGetUniformLocation(p.id(), "u_fog_far")),
        fog_colour(glGetUniformLocation(p.id(), "u_fog_colour")) {}
};

ShadingUniforms built(const Program& p, const render::ShaderSource& src) {
  build_program(p, src);
  return ShadingUniforms(p);
}

/// A ground program (the overview's or the robot cameras') and its uniforms.
struct GroundProgram {
  Program prog;
  ShadingUniforms shading;
  GLint view_proj, extent, domain, textured, texture, plain, outside, robot, range;

  explicit GroundProgram(const render::ShaderSource& src)
      : shading(built(prog, src)),
        view_proj(glGetUniformLocation(prog.id(), "u_view_proj")),
        extent(glGetUniformLocation(prog.id(), "u_extent")),
        domain(glGetUniformLocation(prog.id(), "u_domain")),
        textured(glGetUniformLocation(prog.id(), "u_textured")),
        texture(glGetUniformLocation(prog.id(), "u_texture")),
        plain(glGetUniformLocation(prog.id(), "u_plain")),
        outside(glGetUniformLocation(prog.id(), "u_outside")),
        robot(glGetUniformLocation(prog.id(), "u_robot")),
        range(glGetUniformLocation(prog.id(), "u_range")) {}
};

/// Robot i's camera for one frame: its matrices, planes and where the horizon lies.
struct CameraView {
  Eigen::Matrix4f view_proj;
  Eigen::Vector4f depth_row;  ///< distance along the optical axis of a world point (x, y, z, 1)
  double near = 0, far = 0;
  float horizon_y = 0;  ///< window row (from the bottom) of the horizontal through the eye
};

/// GL reads rows bottom first; images hold them top first.
template <class T, int Channels>
void flip_rows(const std::vector<T>& bottom_first, int width, int height, Image<T, Channels>& out) {
  const std::size_t row = static_cast<std::size_t>(width) * Channels;
  const std::size_t h = static_cast<std::size_t>(height);
  out.width = width;
  out.height = height;
  out.pixels.resize(row * h);
  for (std::size_t y = 0; y < h; ++y) {
    std::copy_n(bottom_first.begin() + static_cast<std::ptrdiff_t>((h - 1 - y) * row), row,
                out.pixels.begin() + static_cast<std::ptrdiff_t>(y * row));
  }
}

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

  Program mesh_prog, sky_prog, line_prog, mesh_id_prog, ground_id_prog;
  struct {
    GLint view_proj, model, normal_matrix, colour;
  } mu{};
  struct {
    GLint bottom, horizon, span, zenith;
  } su{};
  struct {
    GLint view_proj, model, id;
  } miu{};
  struct {
    GLint view_proj, extent, id;
  } giu{};
  ShadingUniforms mesh_shading, sky_shading;
  GroundProgram overview_ground, camera_ground;
  GLint lu_view_proj = -1;

  GpuMesh robot;
  double robot_scale = 1.0;  ///< of the robot mesh, so that its reach is opt.robot_radius
  GpuMesh obstacle;
  VertexArray ground_vao;
  Buffer ground_vbo;
  VertexArray line_vao;
  Buffer line_vbo;
  std::size_t line_capacity = 0;  ///< bytes allocated in line_vbo
  GroundLines lines;

  Canvas camera_canvas;
  Canvas overview_canvas;
  Target sensor_target;                             ///< body ids (R32UI) and depth, single-sampled
  std::map<std::pair<int, int>, Texture> textures;  ///< one per ground-image size
  GLint max_texture = 0;

  std::vector<std::uint8_t> pixels;  ///< readback scratch, bottom row first
  std::vector<float> depths;
  std::vector<std::uint32_t> id_rows;

  explicit Impl(const RenderOptions& o)
      : opt(validated(o)),
        egl(o.device),
        mesh_shading(built(mesh_prog, render::kMeshShader)),
        sky_shading(built(sky_prog, render::kSkyShader)),
        overview_ground(render::kGroundShader),
        camera_ground(render::kCameraGroundShader),
        robot(o.robot_mesh.indices.empty() ? render::default_robot_mesh() : o.robot_mesh),
        obstacle(o.obstacle_mesh.indices.empty() ? render::default_obstacle_mesh()
                                                 : o.obstacle_mesh),
        camera_canvas(o.camera.width, o.camera.height, device_samples(o.samples), "camera"),
        overview_canvas(o.overview_width, o.overview_height, device_samples(o.samples), "overview"),
        sensor_target(o.camera.width, o.camera.height, GL_R32UI, 1, "sensor") {
    if (o.robot_radius > 0.0 && robot.reach > 0.0f) robot_scale = o.robot_radius / robot.reach;
    // The meshes are on the GPU: drop the copies.
    opt.robot_mesh = {};
    opt.obstacle_mesh = {};

    build_program(line_prog, render::kLineShader);
    build_program(mesh_id_prog, render::kMeshIdShader);
    build_program(ground_id_prog, render::kGroundIdShader);
    const auto at = [](const Program& p, const char* name) {
      return glGetUniformLocation(p.id(), name);
    };
    mu = {at(mesh_prog, "u_view_proj"), at(mesh_prog, "u_model"), at(mesh_prog, "u_normal_matrix"),
          at(mesh_prog, "u_colour")};
    su = {at(sky_prog, "u_bottom"), at(sky_prog, "u_horizon"), at(sky_prog, "u_span"),
          at(sky_prog, "u_zenith")};
    miu = {at(mesh_id_prog, "u_view_proj"), at(mesh_id_prog, "u_model"), at(mesh_id_prog, "u_id")};
    giu = {at(ground_id_prog, "u_view_proj"), at(ground_id_prog, "u_extent"),
           at(ground_id_prog, "u_id")};
    lu_view_proj = at(line_prog, "u_view_proj");

    const Eigen::Vector3f light = Eigen::Vector3f(0.40f, 0.30f, 0.85f).normalized();
    for (const auto& [prog, u] :
         {std::pair{&mesh_prog, &mesh_shading}, std::pair{&sky_prog, &sky_shading},
          std::pair{&overview_ground.prog, &overview_ground.shading},
          std::pair{&camera_ground.prog, &camera_ground.shading}}) {
      glUseProgram(prog->id());
      glUniform3f(u->light_dir, light.x(), light.y(), light.z());
      glUniform3f(u->fog_colour, kHorizon.x(), kHorizon.y(), kHorizon.z());
    }
    glUseProgram(sky_prog.id());
    glUniform3f(su.zenith, kZenith.x(), kZenith.y(), kZenith.z());
    for (const GroundProgram* g : {&overview_ground, &camera_ground}) {
      glUseProgram(g->prog.id());
      glUniform1i(g->texture, 0);
      glUniform3f(g->plain, kPlainGround.x(), kPlainGround.y(), kPlainGround.z());
      glUniform3f(g->outside, kOutside.x(), kOutside.y(), kOutside.z());
    }
    glUseProgram(ground_id_prog.id());
    glUniform1ui(giu.id, 0u);
    glUseProgram(0);

    const std::array<float, 12> unit = render::unit_square();
    glBindVertexArray(ground_vao.id());
    glBindBuffer(GL_ARRAY_BUFFER, ground_vbo.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(sizeof(float) * unit.size()), unit.data(),
                 GL_STATIC_DRAW);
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
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(3 * sizeof(float)));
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

  /// The requested samples per pixel, at most what the device's renderbuffers take; 0 asks for
  /// 4 on a GPU and 1 on a software rasteriser, where 4 samples cost 2.5 times the frame.
  static int device_samples(int requested) {
    if (requested == 0) {
      const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
      const std::string name = r != nullptr ? r : "";
      const bool software = name.find("llvmpipe") != std::string::npos ||
                            name.find("softpipe") != std::string::npos ||
                            name.find("swrast") != std::string::npos;
      requested = software ? 1 : 4;
    }
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    return std::clamp(requested, 1, std::max(1, static_cast<int>(max_samples)));
  }

  /// Robot i's camera, with the checks every camera frame makes.
  CameraView camera_view(const RenderScene& scene, std::size_t i, const char* what) const {
    if (i >= scene.robots.size()) {
      throw RenderError(std::string(what) + ": robot " + std::to_string(i) + " of " +
                        std::to_string(scene.robots.size()));
    }
    const CameraSpec& cam = opt.camera;
    check_scene(scene, cam.near_plane);
    CameraView v;
    v.near = cam.near_plane;
    v.far = camera_far_plane(scene.domain, scene.sensing.R);
    const Eigen::Matrix4d view = render::robot_camera_view(scene.robots[i], cam);
    const Eigen::Matrix4d proj = render::robot_camera_projection(cam, scene.sensing.alpha, v.far);
    v.view_proj = to_float(proj * view);
    v.depth_row = (-view.row(2)).transpose().cast<float>();
    const double th = scene.robots[i].theta;
    const Eigen::Vector4d h = proj * view * Eigen::Vector4d(std::cos(th), std::sin(th), 0.0, 0.0);
    v.horizon_y = static_cast<float>((0.5 * h.y() / h.w() + 0.5) * cam.height);
    return v;
  }

  /// Binds the texture of `img`, uploading its pixels.
  void bind_ground(const BgrImage& img, const char* what) {
    if (img.width < 1 || img.height < 1 || img.width > max_texture || img.height > max_texture) {
      throw RenderError(std::string(what) + ": " + std::to_string(img.width) + " x " +
                        std::to_string(img.height) + " cells, must be in [1, " +
                        std::to_string(max_texture) + "] each way");
    }
    if (img.pixels.size() != img.value_count()) {
      throw RenderError(std::string(what) + ": " + std::to_string(img.width) + " x " +
                        std::to_string(img.height) + " cells need " +
                        std::to_string(img.value_count()) + " bytes, got " +
                        std::to_string(img.pixels.size()));
    }
    const auto key = std::make_pair(img.width, img.height);
    auto it = textures.find(key);
    glActiveTexture(GL_TEXTURE0);
    if (it == textures.end()) {
      if (textures.size() >= 8) textures.clear();  // sizes come and go: keep a handful
      it = textures.emplace(key, Texture()).first;
      glBindTexture(GL_TEXTURE_2D, it->second.id());
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, img.width, img.height, 0, GL_BGR, GL_UNSIGNED_BYTE,
                   nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    } else {
      glBindTexture(GL_TEXTURE_2D, it->second.id());
    }
    // Row 0 of the image (the top of D) goes to t = 0; the shader samples t = (ymax - y) / H.
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, img.width, img.height, GL_BGR, GL_UNSIGNED_BYTE,
                    img.pixels.data());
  }

  /// The ground's quad: beyond the far plane from anywhere in D, so that it reaches the horizon.
  static Eigen::Vector4f ground_extent(const RenderScene& s) {
    const Domain& d = s.domain;
    const double pad = camera_far_plane(d, s.sensing.R) + 10.0;
    return Eigen::Vector4d(d.xmin - pad, d.ymin - pad, d.xmax + pad, d.ymax + pad).cast<float>();
  }

  /// The haze of the programs that light: towards the camera's far plane, or none (far = 0).
  static void set_fog(const ShadingUniforms& u, const Eigen::Vector4f& depth_row, double far) {
    glUniform4fv(u.depth_row, 1, depth_row.data());
    glUniform1f(u.fog_far, static_cast<float>(far));
  }

  /// The ground plane, showing `img` over D (plain ground when null); for robot i's camera
  /// `cam` (else the overview) with the grid, robot i's range arc and the haze.
  void draw_ground(const RenderScene& s, const Eigen::Matrix4f& vp, const BgrImage* img,
                   const char* what, const CameraView* cam, const Pose* robot_pose) {
    const bool textured = img != nullptr;
    if (textured) bind_ground(*img, what);
    const Domain& d = s.domain;
    const Eigen::Vector4f extent = ground_extent(s);
    const GroundProgram& g = cam ? camera_ground : overview_ground;
    glUseProgram(g.prog.id());
    glUniformMatrix4fv(g.view_proj, 1, GL_FALSE, vp.data());
    glUniform4fv(g.extent, 1, extent.data());
    glUniform4f(g.domain, static_cast<float>(d.xmin), static_cast<float>(d.ymin),
                static_cast<float>(d.xmax), static_cast<float>(d.ymax));
    glUniform1i(g.textured, textured ? 1 : 0);
    if (cam) {
      set_fog(g.shading, cam->depth_row, cam->far);
      glUniform4f(g.robot, static_cast<float>(robot_pose->x), static_cast<float>(robot_pose->y),
                  static_cast<float>(std::cos(robot_pose->theta)),
                  static_cast<float>(std::sin(robot_pose->theta)));
      glUniform2f(g.range, static_cast<float>(s.sensing.R),
                  static_cast<float>(std::cos(s.sensing.alpha)));
    }
    glBindVertexArray(ground_vao.id());
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }

  /// Calls f(mesh, model matrix, colour, body id) for the obstacles and every robot but `skip`.
  template <class F>
  void for_each_body(const RenderScene& s, std::size_t skip, F&& f) const {
    const std::size_t n = s.robots.size();
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      const Obstacle& o = s.obstacles[k];
      f(obstacle, model_matrix(o.centre.x(), o.centre.y(), 0.0, o.radius, o.radius, o.height),
        Eigen::Vector3f(1, 1, 1), obstacle_body_id(n, k));
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (i == skip) continue;
      const Pose& p = s.robots[i];
      const Eigen::Vector3f& c = i < s.robot_colours.size() ? s.robot_colours[i] : palette(i);
      f(robot, model_matrix(p.x, p.y, p.theta, robot_scale, robot_scale, robot_scale), c,
        robot_body_id(i));
    }
  }

  /// Obstacles, and every robot but `skip`, lit (and hazed for a camera).
  void draw_objects(const RenderScene& s, const Eigen::Matrix4f& vp, std::size_t skip,
                    const CameraView* fog) {
    glUseProgram(mesh_prog.id());
    glUniformMatrix4fv(mu.view_proj, 1, GL_FALSE, vp.data());
    set_fog(mesh_shading, fog ? fog->depth_row : Eigen::Vector4f::Zero(), fog ? fog->far : 0.0);
    for_each_body(s, skip,
                  [&](const GpuMesh& m, const Eigen::Matrix4d& model, const Eigen::Vector3f& c,
                      std::uint32_t) {
                    const Eigen::Matrix4f mf = to_float(model);
                    const Eigen::Matrix3f nm =
                        model.topLeftCorner<3, 3>().inverse().transpose().cast<float>();
                    glUniformMatrix4fv(mu.model, 1, GL_FALSE, mf.data());
                    glUniformMatrix3fv(mu.normal_matrix, 1, GL_FALSE, nm.data());
                    glUniform3f(mu.colour, c.x(), c.y(), c.z());
                    glBindVertexArray(m.vao.id());
                    glDrawArrays(GL_TRIANGLES, 0, m.count);
                  });
  }

  /// The sky above the horizon wherever nothing was drawn, from the horizon colour up to the
  /// zenith's; below the horizon what nothing covered keeps the clear colour, the horizon's.
  void draw_sky(const CameraView& v) {
    const float h = static_cast<float>(opt.camera.height);
    if (v.horizon_y >= h) return;
    glUseProgram(sky_prog.id());
    glUniform1f(su.bottom, std::max(-1.0f, 2.0f * v.horizon_y / h - 1.0f));
    glUniform1f(su.horizon, v.horizon_y);
    glUniform1f(su.span, 0.8f * h);
    glDepthMask(GL_FALSE);
    glBindVertexArray(ground_vao.id());  // the core profile draws only with a vertex array bound
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glDepthMask(GL_TRUE);
  }

  /// Robot i's view into the sensor target: the ground (id 0) and every body but robot i's.
  void draw_ids(const RenderScene& s, std::size_t i, const CameraView& v) {
    begin(sensor_target);
    const GLuint none = 0;
    glClearBufferuiv(GL_COLOR, 0, &none);
    const Eigen::Vector4f extent = ground_extent(s);
    glUseProgram(ground_id_prog.id());
    glUniformMatrix4fv(giu.view_proj, 1, GL_FALSE, v.view_proj.data());
    glUniform4fv(giu.extent, 1, extent.data());
    glBindVertexArray(ground_vao.id());
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glUseProgram(mesh_id_prog.id());
    glUniformMatrix4fv(miu.view_proj, 1, GL_FALSE, v.view_proj.data());
    for_each_body(s, i,
                  [&](const GpuMesh& m, const Eigen::Matrix4d& model, const Eigen::Vector3f&,
                      std::uint32_t id) {
                    const Eigen::Matrix4f mf = to_float(model);
                    glUniformMatrix4fv(miu.model, 1, GL_FALSE, mf.data());
                    glUniform1ui(miu.id, id);
                    glBindVertexArray(m.vao.id());
                    glDrawArrays(GL_TRIANGLES, 0, m.count);
                  });
  }

  void draw_lines(const Eigen::Matrix4f& vp) {
    const std::vector<float>& v = lines.vertices;
    if (v.empty()) return;
    const std::size_t bytes = v.size() * sizeof(float);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo.id());
    if (bytes > line_capacity) {
      line_capacity = std::max(bytes, 2 * line_capacity);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(line_capacity), nullptr,
                   GL_DYNAMIC_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), v.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glUseProgram(line_prog.id());
    glUniformMatrix4fv(lu_view_proj, 1, GL_FALSE, vp.data());
    glBindVertexArray(line_vao.id());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(v.size() / 6));
  }

  /// Binds t for drawing and clears its depth (and its colour to `clear` when given).
  void begin(const Target& t, const Eigen::Vector3f* clear = nullptr) {
    egl.make_current();
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo.id());
    glViewport(0, 0, t.width, t.height);
    glClearDepth(1.0);
    GLbitfield bits = GL_DEPTH_BUFFER_BIT;
    if (clear) {
      glClearColor(clear->x(), clear->y(), clear->z(), 1.0f);
      bits |= GL_COLOR_BUFFER_BIT;
    }
    glClear(bits);
  }

  void read_colour(const Target& t, BgrImage& out) {
    pixels.resize(static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height) * 3);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo.id());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, t.width, t.height, GL_BGR, GL_UNSIGNED_BYTE, pixels.data());
    flip_rows(pixels, t.width, t.height, out);
  }

  void read_depth(const Target& t, double near, double far, DepthImage& out) {
    const std::size_t w = static_cast<std::size_t>(t.width), h = static_cast<std::size_t>(t.height);
    depths.resize(w * h);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo.id());
    glReadPixels(0, 0, t.width, t.height, GL_DEPTH_COMPONENT, GL_FLOAT, depths.data());
    out.width = t.width;
    out.height = t.height;
    out.pixels.resize(w * h);
    for (std::size_t y = 0; y < h; ++y) {
      const float* src = depths.data() + (h - 1 - y) * w;
      float* dst = out.pixels.data() + y * w;
      for (std::size_t x = 0; x < w; ++x) dst[x] = render::depth_metres(src[x], near, far);
    }
  }

  void read_ids(IdImage& out) {
    const Target& t = sensor_target;
    id_rows.resize(static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo.id());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, t.width, t.height, GL_RED_INTEGER, GL_UNSIGNED_INT, id_rows.data());
    flip_rows(id_rows, t.width, t.height, out);
  }
};

Renderer::Renderer(const RenderOptions& opt) : impl_(std::make_unique<Impl>(opt)) {}

Renderer::~Renderer() = default;

const std::string& Renderer::device() const { return impl_->egl.device(); }
const std::string& Renderer::gl_renderer() const { return impl_->egl.gl_renderer(); }
int Renderer::samples() const { return impl_->camera_canvas.samples(); }

void Renderer::robot_camera(const RenderScene& scene, std::size_t i, BgrImage& colour,
                            DepthImage* depth, IdImage* ids) {
  Impl& m = *impl_;
  const CameraView v = m.camera_view(scene, i, "robot_camera");
  const BgrImage* ground = scene.overview_ground;
  const char* what = "overview_ground";
  if (i < scene.robot_ground.size() && scene.robot_ground[i] != nullptr) {
    ground = scene.robot_ground[i];
    what = "robot_ground";
  }

  m.begin(m.camera_canvas.draw(), &kHorizon);
  m.draw_ground(scene, v.view_proj, ground, what, &v, &scene.robots[i]);
  m.draw_objects(scene, v.view_proj, i, &v);  // the robot's own body would block its camera
  m.draw_sky(v);
  m.camera_canvas.resolve();
  m.read_colour(m.camera_canvas.single, colour);
  // A multisampled depth buffer holds several surfaces per pixel: depth then comes from the
  // single-sampled id pass, as robot_sensor's.
  if (ids != nullptr || (depth != nullptr && m.camera_canvas.ms)) {
    m.draw_ids(scene, i, v);
    if (ids != nullptr) m.read_ids(*ids);
    if (depth != nullptr) m.read_depth(m.sensor_target, v.near, v.far, *depth);
  } else if (depth != nullptr) {
    m.read_depth(m.camera_canvas.single, v.near, v.far, *depth);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("robot_camera");
}

void Renderer::robot_sensor(const RenderScene& scene, std::size_t i, DepthImage& depth,
                            IdImage& ids) {
  Impl& m = *impl_;
  const CameraView v = m.camera_view(scene, i, "robot_sensor");
  m.draw_ids(scene, i, v);
  m.read_ids(ids);
  m.read_depth(m.sensor_target, v.near, v.far, depth);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("robot_sensor");
}

void Renderer::overview(const RenderScene& scene, BgrImage& colour) {
  Impl& m = *impl_;
  check_scene(scene, m.opt.camera.near_plane);
  const Target& tgt = m.overview_canvas.single;

  // Everything drawn lies between the ground's outside (z = -1) and above the tallest thing.
  double ztop = std::max(10.0, m.robot_scale * m.robot.top + 1.0);
  for (const Obstacle& o : scene.obstacles) ztop = std::max(ztop, o.height + 1.0);
  const render::OverviewWindow win = render::overview_window(scene.domain, tgt.width, tgt.height);
  const Eigen::Matrix4f vp = to_float(render::overview_projection(win, -1.0, ztop));

  // Footprint outlines and waypoints (circle and cross), a few pixels wide.
  const double mpp = win.metres_per_pixel;
  const double hw = mpp * render::overview_line_width(tgt.width, tgt.height) / 2.0;
  m.lines.clear();
  const double R = scene.sensing.R, a = scene.sensing.alpha;
  const int arc_segments = std::clamp(static_cast<int>(std::ceil(2 * a * R / (4 * mpp))), 8, 128);
  for (const Pose& p : scene.robots) {
    m.lines.add_closed(sector_outline(scene.sensing, p, arc_segments), hw, 0.02, kFootprint);
  }
  const double wr = std::max(5.0 * mpp, 0.25);
  for (const Eigen::Vector2d& w : scene.waypoints)
    m.lines.add_waypoint(w, wr, hw * 0.75, 0.03, kWaypoint);

  m.begin(m.overview_canvas.draw(), &kOutside);
  m.draw_ground(scene, vp, scene.overview_ground, "overview_ground", nullptr, nullptr);
  m.draw_objects(scene, vp, scene.robots.size(), nullptr);
  m.draw_lines(vp);
  m.overview_canvas.resolve();
  m.read_colour(tgt, colour);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("overview");
}

}  // namespace covsim
