// A headless EGL display and OpenGL 3.3 core context with no surface (render into FBOs).
// Private to src/render: included only by the render .cpp files. EGL's handles are kept as
// void* here so that this header pulls in no EGL (nor X11) declarations.
#pragma once

#include <optional>
#include <string>

namespace covsim::render {

/// Owns an initialised EGLDisplay (terminated in the destructor once no other EglContext of
/// this process uses the same display) and a context made current on the constructing thread.
///
/// Display choice: an explicit device index (the argument, else the environment variable
/// COVSIM_EGL_DEVICE) must name an EGL device (EGL_EXT_device_enumeration) or the constructor
/// throws RenderError naming the index and the number of devices. Without one: the first device
/// that is not EGL_MESA_device_software (a GPU), then the software device(s), then Mesa's
/// surfaceless platform. When none gives a context, RenderError lists every attempt with its
/// EGL error and ends with "run with --no-render to simulate without frames".
class EglContext {
 public:
  explicit EglContext(std::optional<int> device);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes this context current on the calling thread (no-op when it already is).
  void make_current() const;

  /// e.g. "EGL device 1 of 2 (software: llvmpipe)" or "surfaceless platform".
  const std::string& device() const { return device_; }
  /// GL_RENDERER, GL_VERSION of the context.
  const std::string& gl_renderer() const { return gl_renderer_; }
  const std::string& gl_version() const { return gl_version_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  void* surface_ = nullptr;  // EGLSurface: a tiny pbuffer, only without EGL_KHR_surfaceless_context
  std::string device_;
  std::string gl_renderer_;
  std::string gl_version_;
};

}  // namespace covsim::render
