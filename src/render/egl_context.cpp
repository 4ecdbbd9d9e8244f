#include "covsim/render/egl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <cerrno>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

#include "covsim/render/render_error.hpp"

namespace covsim::render {

namespace {

constexpr const char* kNoRender = "run with --no-render to simulate without frames";

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    case EGL_BAD_DEVICE_EXT:
      return "EGL_BAD_DEVICE_EXT";
    default: {
      std::ostringstream s;
      s << "EGL error 0x" << std::hex << e;
      return s.str();
    }
  }
}

std::string last_error() { return egl_error_name(eglGetError()); }

/// True when the space-separated list `list` holds the token `name`.
bool has_token(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::string l(list), n(name);
  std::size_t pos = 0;
  while ((pos = l.find(n, pos)) != std::string::npos) {
    const bool start = pos == 0 || l[pos - 1] == ' ';
    const std::size_t end = pos + n.size();
    if (start && (end == l.size() || l[end] == ' ')) return true;
    pos = end;
  }
  return false;
}

// eglGetPlatformDisplayEXT returns the same EGLDisplay for the same device, and eglTerminate
// ends every context on it: count the users in this process, terminate with the last one.
std::mutex& display_mutex() {
  static std::mutex m;
  return m;
}
std::map<EGLDisplay, int>& display_users() {
  static std::map<EGLDisplay, int> users;
  return users;
}
void acquire_display(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(display_mutex());
  ++display_users()[d];
}
void release_display(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(display_mutex());
  auto it = display_users().find(d);
  if (it == display_users().end() || --it->second <= 0) {
    if (it != display_users().end()) display_users().erase(it);
    eglTerminate(d);
  }
}

struct Candidate {
  std::string name;               ///< for the device string and the error list
  EGLDeviceEXT device = nullptr;  ///< null: the surfaceless platform
};

struct DeviceApi {
  const char* client_ext = nullptr;
  PFNEGLQUERYDEVICESEXTPROC query_devices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC query_device_string = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;

  DeviceApi() {
    client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    // GLVND hands out a stub for any name: trust a pointer only when the extension is listed.
    if (has_token(client_ext, "EGL_EXT_device_enumeration") ||
        has_token(client_ext, "EGL_EXT_device_base")) {
      query_devices =
          reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    }
    if (has_token(client_ext, "EGL_EXT_device_query") ||
        has_token(client_ext, "EGL_EXT_device_base")) {
      query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
          eglGetProcAddress("eglQueryDeviceStringEXT"));
    }
    if (has_token(client_ext, "EGL_EXT_platform_base")) {
      get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
          eglGetProcAddress("eglGetPlatformDisplayEXT"));
    }
  }

  bool can_enumerate() const { return query_devices != nullptr; }

  std::vector<EGLDeviceEXT> devices() const {
    std::vector<EGLDeviceEXT> out;
    if (!query_devices) return out;
    EGLint n = 0;
    if (!query_devices(0, nullptr, &n) || n <= 0) return out;
    out.resize(static_cast<std::size_t>(n));
    if (!query_devices(n, out.data(), &n)) return {};
    out.resize(static_cast<std::size_t>(n));
    return out;
  }

  std::string device_string(EGLDeviceEXT d, EGLint name) const {
    if (!query_device_string) return {};
    const char* s = query_device_string(d, name);
    return s ? std::string(s) : std::string();
  }

  bool is_software(EGLDeviceEXT d) const {
    const std::string ext = device_string(d, EGL_EXTENSIONS);
    return has_token(ext.c_str(), "EGL_MESA_device_software");
  }

  /// "software", "GPU: /dev/dri/renderD128", "GPU: NVIDIA ..." as far as the driver tells.
  std::string describe(EGLDeviceEXT d) const {
    const std::string ext = device_string(d, EGL_EXTENSIONS);
    std::string what = is_software(d) ? "software" : "GPU";
    std::string detail;
    if (has_token(ext.c_str(), "EGL_EXT_device_query_name"))
      detail = device_string(d, EGL_RENDERER_EXT);
    if (detail.empty() && has_token(ext.c_str(), "EGL_EXT_device_drm_render_node")) {
      detail = device_string(d, EGL_DRM_RENDER_NODE_FILE_EXT);
    }
    if (detail.empty() && has_token(ext.c_str(), "EGL_EXT_device_drm"))
      detail = device_string(d, EGL_DRM_DEVICE_FILE_EXT);
    return detail.empty() ? what : what + ": " + detail;
  }
};

/// The requested device index, from the argument or COVSIM_EGL_DEVICE; throws on a bad value.
std::optional<int> requested_device(std::optional<int> arg, std::string& source) {
  if (arg) {
    source = "--device";
    return arg;
  }
  const char* env = std::getenv("COVSIM_EGL_DEVICE");
  if (env == nullptr || *env == '\0') return std::nullopt;
  source = "COVSIM_EGL_DEVICE";
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (errno != 0 || end == env || *end != '\0' || v < 0 || v > 1000000) {
    throw RenderError(
        std::string("COVSIM_EGL_DEVICE = '") + env +
        "': not an EGL device index (a non-negative integer); unset it to pick a device "
        "automatically, or " +
        kNoRender);
  }
  return static_cast<int>(v);
}

// The devices to try, in order: the one asked for (`source` says by what), else every GPU,
// then every software device, then the surfaceless platform. Throws when the one asked for
// does not exist.
std::vector<Candidate> device_candidates(const DeviceApi& api,
                                         const std::vector<EGLDeviceEXT>& devices,
                                         std::optional<int> wanted, const std::string& source) {
  const std::size_t n_dev = devices.size();
  auto device_name = [&](std::size_t i) {
    return "EGL device " + std::to_string(i) + " of " + std::to_string(n_dev) + " (" +
           api.describe(devices[i]) + ")";
  };
  std::vector<Candidate> candidates;
  if (wanted) {
    const int w = *wanted;
    if (!api.can_enumerate()) {
      throw RenderError(
          "EGL device " + std::to_string(w) + " requested (" + source +
          ") but this EGL cannot enumerate devices (no EGL_EXT_device_enumeration); " + kNoRender);
    }
    if (w < 0 || static_cast<std::size_t>(w) >= n_dev) {
      std::string range = n_dev == 0 ? std::string("there are none")
                                     : "valid indices are 0 to " + std::to_string(n_dev - 1);
      throw RenderError("EGL device " + std::to_string(w) + " requested (" + source + ") but " +
                        std::to_string(n_dev) + " EGL device(s) exist (" + range + "); " +
                        kNoRender);
    }
    candidates.push_back(
        {device_name(static_cast<std::size_t>(w)), devices[static_cast<std::size_t>(w)]});
  } else {
    for (std::size_t i = 0; i < n_dev; ++i) {
      if (!api.is_software(devices[i])) candidates.push_back({device_name(i), devices[i]});
    }
    for (std::size_t i = 0; i < n_dev; ++i) {
      if (api.is_software(devices[i])) candidates.push_back({device_name(i), devices[i]});
    }
    candidates.push_back({"surfaceless platform", nullptr});
  }
  return candidates;
}

// The candidate's display, initialised and counted as used (release_display gives it back);
// EGL_NO_DISPLAY with `why` set when it cannot be had.
EGLDisplay open_display(const DeviceApi& api, const Candidate& c, std::string& why) {
  EGLDisplay dpy = EGL_NO_DISPLAY;
  if (c.device != nullptr) {
    if (!api.get_platform_display || !has_token(api.client_ext, "EGL_EXT_platform_device")) {
      why = "EGL_EXT_platform_device not offered";
      return EGL_NO_DISPLAY;
    }
    dpy = api.get_platform_display(EGL_PLATFORM_DEVICE_EXT, c.device, nullptr);
  } else {
    if (!api.get_platform_display || !has_token(api.client_ext, "EGL_MESA_platform_surfaceless")) {
      why = "EGL_MESA_platform_surfaceless not offered";
      return EGL_NO_DISPLAY;
    }
    dpy = api.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (dpy == EGL_NO_DISPLAY) {
    why = "eglGetPlatformDisplayEXT failed (" + last_error() + ")";
    return EGL_NO_DISPLAY;
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) {
    why = "eglInitialize failed (" + last_error() + ")";
    return EGL_NO_DISPLAY;
  }
  acquire_display(dpy);
  return dpy;
}

// An OpenGL 3.3 core context, current on this thread, with what it says it is.
struct CurrentContext {
  EGLContext ctx = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;  ///< a tiny pbuffer, only without surfaceless contexts
  std::string renderer, version;        ///< GL_RENDERER, GL_VERSION
};

// Makes the context on an open display; without one, sets `why`, undoes what it made and
// releases the display.
std::optional<CurrentContext> make_context(EGLDisplay dpy, std::string& why) {
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext ctx = EGL_NO_CONTEXT;
  auto give_up = [&](const std::string& what) {
    why = what;
    if (ctx != EGL_NO_CONTEXT) {
      eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(dpy, ctx);
    }
    if (surface != EGL_NO_SURFACE) eglDestroySurface(dpy, surface);
    release_display(dpy);
    return std::nullopt;
  };

  const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                   EGL_PBUFFER_BIT,
                                   EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_DEPTH_SIZE,
                                   24,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n_config = 0;
  if (!eglChooseConfig(dpy, config_attribs, &config, 1, &n_config) || n_config < 1)
    return give_up("eglChooseConfig found no pbuffer OpenGL RGB8/depth24 config (" + last_error() +
                   ")");
  if (!eglBindAPI(EGL_OPENGL_API))
    return give_up("eglBindAPI(EGL_OPENGL_API) failed (" + last_error() + ")");
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    3,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, context_attribs);
  if (ctx == EGL_NO_CONTEXT)
    return give_up("eglCreateContext (OpenGL 3.3 core) failed (" + last_error() + ")");
  if (!has_token(eglQueryString(dpy, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
    const EGLint pbuffer_attribs[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
    surface = eglCreatePbufferSurface(dpy, config, pbuffer_attribs);
    if (surface == EGL_NO_SURFACE)
      return give_up("no EGL_KHR_surfaceless_context and eglCreatePbufferSurface failed (" +
                     last_error() + ")");
  }
  if (!eglMakeCurrent(dpy, surface, surface, ctx))
    return give_up("eglMakeCurrent failed (" + last_error() + ")");
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (renderer == nullptr || version == nullptr)
    return give_up("the context answers no GL_RENDERER (GL error " + std::to_string(glGetError()) +
                   ")");
  return CurrentContext{ctx, surface, renderer, version};
}

// Mesa's devices answer no name: "software" alone reads better with the renderer's name.
std::string device_label(std::string name, const std::string& gl_renderer) {
  const std::string soft = "(software)";
  if (name.size() >= soft.size() &&
      name.compare(name.size() - soft.size(), soft.size(), soft) == 0) {
    name.replace(name.size() - soft.size(), soft.size(),
                 "(software: " + gl_renderer.substr(0, gl_renderer.find(' ')) + ")");
  }
  return name;
}

}  // namespace

EglContext::EglContext(std::optional<int> device_arg) {
  const DeviceApi api;
  std::string source;
  const std::optional<int> wanted = requested_device(device_arg, source);
  const std::vector<EGLDeviceEXT> devices = api.devices();
  const std::vector<Candidate> candidates = device_candidates(api, devices, wanted, source);

  std::vector<std::string> attempts;
  if (!api.can_enumerate() && !wanted)
    attempts.push_back("device enumeration: EGL_EXT_device_enumeration not offered");
  else if (devices.empty() && !wanted)
    attempts.push_back("device enumeration: no EGL devices");

  for (const Candidate& c : candidates) {
    std::string why;
    const EGLDisplay dpy = open_display(api, c, why);
    std::optional<CurrentContext> made;
    if (dpy != EGL_NO_DISPLAY) made = make_context(dpy, why);
    if (!made) {
      attempts.push_back(c.name + ": " + why);
      continue;
    }
    display_ = dpy;
    context_ = made->ctx;
    surface_ = made->surface;
    gl_renderer_ = made->renderer;
    gl_version_ = made->version;
    device_ = device_label(c.name, gl_renderer_);
    return;
  }

  std::ostringstream msg;
  msg << "no EGL display with an OpenGL 3.3 core context could be made; tried:";
  for (const std::string& a : attempts) msg << "\n  - " << a;
  msg << "\n" << kNoRender;
  throw RenderError(msg.str());
}

EglContext::~EglContext() {
  if (display_ == nullptr) return;
  auto dpy = static_cast<EGLDisplay>(display_);
  if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) {
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(dpy, static_cast<EGLContext>(context_));
  if (surface_ != nullptr) eglDestroySurface(dpy, static_cast<EGLSurface>(surface_));
  release_display(dpy);
}

void EglContext::make_current() const {
  if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) return;
  auto surface = surface_ != nullptr ? static_cast<EGLSurface>(surface_) : EGL_NO_SURFACE;
  if (!eglMakeCurrent(static_cast<EGLDisplay>(display_), surface, surface,
                      static_cast<EGLContext>(context_))) {
    throw RenderError("eglMakeCurrent failed for " + device_ + " (" + last_error() + ")");
  }
}

}  // namespace covsim::render
