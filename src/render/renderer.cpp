#include "render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "core/sector.hpp"
#include "render/builtin_meshes.hpp"
#include "render/camera_math.hpp"
#include "render/egl_context.hpp"
#include "render/gl_objects.hpp"
#include "render/shaders.hpp"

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

// Colours (linear RGB in [0, 1]) of what is not the scene's own.
const Eigen::Vector3f kSky(0.72f, 0.80f, 0.90f);       // camera background beyond the far plane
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
    throw RenderError(
        "sensing.R = " + num(s.sensing.R) +
        ": the camera's far plane must lie beyond camera.near_plane = " + num(near_plane));
  }
}

// ---------------------------------------------------------------------------------------------
// GL helpers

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

void build_program(const Program& p, const render::ShaderSource& src) {
  Shader v(GL_VERTEX_SHADER), f(GL_FRAGMENT_SHADER);
  compile(v, src.vertex, src.name);
  compile(f, src.fragment, src.name);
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
        const Eigen::Vector3f n =
            (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]);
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
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(),
                 GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo.id());
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                 m.indices.data(), GL_STATIC_DRAW);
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
      s << what << " framebuffer " << w << " x " << h << " incomplete (status 0x" << std::hex
        << status << ")";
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
  GroundLines lines;

  Target camera_target;
  Target overview_target;
  std::map<std::pair<int, int>, Texture> textures;  ///< one per ground-image size
  GLint max_texture = 0;

  std::vector<std::uint8_t> pixels;  ///< readback scratch, bottom row first
  std::vector<float> depths;

  explicit Impl(const RenderOptions& o)
      : opt(validated(o)),
        egl(o.device),
        robot(o.robot_mesh.indices.empty() ? render::default_robot_mesh() : o.robot_mesh),
        obstacle(o.obstacle_mesh.indices.empty() ? render::default_obstacle_mesh()
                                                 : o.obstacle_mesh),
        camera_target(o.camera.width, o.camera.height, "camera"),
        overview_target(o.overview_width, o.overview_height, "overview") {
    // The meshes are on the GPU: drop the copies.
    opt.robot_mesh = {};
    opt.obstacle_mesh = {};

    build_program(mesh_prog, render::kMeshShader);
    build_program(ground_prog, render::kGroundShader);
    build_program(line_prog, render::kLineShader);
    mu = {glGetUniformLocation(mesh_prog.id(), "u_view_proj"),
          glGetUniformLocation(mesh_prog.id(), "u_model"),
          glGetUniformLocation(mesh_prog.id(), "u_normal_matrix"),
          glGetUniformLocation(mesh_prog.id(), "u_colour"),
          glGetUniformLocation(mesh_prog.id(), "u_light_dir")};
    gu = {glGetUniformLocation(ground_prog.id(), "u_view_proj"),
          glGetUniformLocation(ground_prog.id(), "u_extent"),
          glGetUniformLocation(ground_prog.id(), "u_domain"),
          glGetUniformLocation(ground_prog.id(), "u_textured"),
          glGetUniformLocation(ground_prog.id(), "u_texture"),
          glGetUniformLocation(ground_prog.id(), "u_plain"),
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

  /// The ground plane, showing `img` over D (plain ground when null).
  void draw_ground(const RenderScene& s, const Eigen::Matrix4f& vp, const BgrImage* img,
                   const char* what) {
    const bool textured = img != nullptr;
    if (textured) bind_ground(*img, what);
    const Domain& d = s.domain;
    const double pad = std::hypot(d.width(), d.height()) + 4 * s.sensing.R + 10.0;
    glUseProgram(ground_prog.id());
    glUniformMatrix4fv(gu.view_proj, 1, GL_FALSE, vp.data());
    glUniform4f(gu.extent, static_cast<float>(d.xmin - pad), static_cast<float>(d.ymin - pad),
                static_cast<float>(d.xmax + pad), static_cast<float>(d.ymax + pad));
    glUniform4f(gu.domain, static_cast<float>(d.xmin), static_cast<float>(d.ymin),
                static_cast<float>(d.xmax), static_cast<float>(d.ymax));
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
      draw_mesh(obstacle,
                model_matrix(o.centre.x(), o.centre.y(), 0.0, o.radius, o.radius, o.height),
                Eigen::Vector3f(1, 1, 1));
    }
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      if (i == skip) continue;
      const Pose& p = s.robots[i];
      const Eigen::Vector3f& c = i < s.robot_colours.size() ? s.robot_colours[i] : palette(i);
      draw_mesh(robot, model_matrix(p.x, p.y, p.theta, 1, 1, 1), c);
    }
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
    for (std::size_t y = 0; y < h; ++y) {
      const float* src = depths.data() + (h - 1 - y) * w;
      float* dst = out.pixels.data() + y * w;
      for (std::size_t x = 0; x < w; ++x) dst[x] = render::depth_metres(src[x], near, far);
    }
  }
};

Renderer::Renderer(const RenderOptions& opt) : impl_(std::make_unique<Impl>(opt)) {}

Renderer::~Renderer() = default;

const std::string& Renderer::device() const { return impl_->egl.device(); }
const std::string& Renderer::gl_renderer() const { return impl_->egl.gl_renderer(); }

void Renderer::robot_camera(const RenderScene& scene, std::size_t i, BgrImage& colour,
                            DepthImage* depth) {
  Impl& m = *impl_;
  if (i >= scene.robots.size()) {
    throw RenderError("robot_camera: robot " + std::to_string(i) + " of " +
                      std::to_string(scene.robots.size()));
  }
  const CameraSpec& cam = m.opt.camera;
  check_scene(scene, cam.near_plane);
  const double near = cam.near_plane, far = scene.sensing.R;
  const Eigen::Matrix4f vp =
      to_float(render::robot_camera_projection(cam, scene.sensing.alpha, far) *
               render::robot_camera_view(scene.robots[i], cam));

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
  const Target& tgt = m.overview_target;

  // Everything drawn lies between the ground's outside (z = -1) and above the tallest thing.
  double ztop = std::max(10.0, static_cast<double>(m.robot.top) + 1.0);
  for (const Obstacle& o : scene.obstacles) ztop = std::max(ztop, o.height + 1.0);
  const render::OverviewWindow win = render::overview_window(scene.domain, tgt.width, tgt.height);
  const Eigen::Matrix4f vp = to_float(render::overview_projection(win, -1.0, ztop));

  // Footprint outlines and waypoints (circle and cross), a few pixels wide.
  const double mpp = win.metres_per_pixel;
  const double hw = mpp * std::max(1.0, std::round(std::min(tgt.width, tgt.height) / 250.0));
  m.lines.clear();
  const double R = scene.sensing.R, a = scene.sensing.alpha;
  const int arc_segments = std::clamp(static_cast<int>(std::ceil(2 * a * R / (4 * mpp))), 8, 128);
  for (const Pose& p : scene.robots) {
    m.lines.add_closed(sector_outline(scene.sensing, p, arc_segments), hw, 0.02, kFootprint);
  }
  const double wr = std::max(5.0 * mpp, 0.25);
  for (const Eigen::Vector2d& w : scene.waypoints)
    m.lines.add_waypoint(w, wr, hw * 0.75, 0.03, kWaypoint);

  m.begin(tgt, kOutside);
  m.draw_ground(scene, vp, scene.overview_ground, "overview_ground");
  m.draw_objects(scene, vp, scene.robots.size());
  m.draw_lines(vp);
  m.read_colour(tgt, colour);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("overview");
}

}  // namespace covsim
