#include "auriga/render/context.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

namespace auriga::render {

ContextBackend resolve_backend(ContextBackend backend) {
  if (backend != ContextBackend::Default) return backend;
  const char* env = std::getenv("AURIGA_GL");
  if (!env || !*env) return ContextBackend::OSMesa;
  const std::string v = env;
  if (v == "osmesa") return ContextBackend::OSMesa;
  if (v == "egl") return ContextBackend::EGL;
  throw std::invalid_argument("AURIGA_GL = " + v + ": expected osmesa or egl");
}

std::string backend_name(ContextBackend backend) {
  return resolve_backend(backend) == ContextBackend::EGL ? "egl" : "osmesa";
}

namespace {

using GetStringFn = const unsigned char* (*)(unsigned int);
constexpr unsigned int kGlVersion = 0x1F02, kGlRenderer = 0x1F01;  // GL_VERSION, GL_RENDERER

std::string gl_string(const Context& c, unsigned int e) {
  const auto get = reinterpret_cast<GetStringFn>(c.proc_address("glGetString"));
  const auto* s = get ? reinterpret_cast<const char*>(get(e)) : nullptr;
  return s ? s : "";
}

class OSMesaContextImpl final : public Context {
 public:
  OSMesaContextImpl() {
    // core 3.3 first (llvmpipe gives 4.5 core), then a compatibility profile
    const int core[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                        OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                        OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    ctx_ = OSMesaCreateContextAttribs(core, nullptr);
    core_ = ctx_ != nullptr;
    if (!ctx_) {
      const int compat[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                            OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
      ctx_ = OSMesaCreateContextAttribs(compat, nullptr);
    }
    if (!ctx_) throw std::runtime_error("render: OSMesa could not create a GL context");
    // all rendering goes to framebuffer objects; the window-system buffer is a dummy
    buffer_.assign(4 * 4 * 4, 0);
    make_current();
  }
  ~OSMesaContextImpl() override {
    if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, 0x1401 /* GL_UNSIGNED_BYTE */, 0, 0);
    OSMesaDestroyContext(ctx_);
  }
  void make_current() override {
    if (OSMesaGetCurrentContext() == ctx_) return;
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), 0x1401 /* GL_UNSIGNED_BYTE */, 4, 4))
      throw std::runtime_error("render: OSMesaMakeCurrent failed");
  }
  bool core_profile() const override { return core_; }
  std::string version() const override { return gl_string(*this, kGlVersion); }
  std::string renderer() const override { return gl_string(*this, kGlRenderer); }
  void* proc_address(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }
  ContextBackend backend() const override { return ContextBackend::OSMesa; }

 private:
  OSMesaContext ctx_ = nullptr;
  bool core_ = false;
  std::vector<unsigned char> buffer_;
};

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// The process's EGL display, initialized once and kept to the end: every context of every
// thread shares it, and eglTerminate would take the others' contexts with it. Surfaceless
// (Mesa: a GPU's render node, else llvmpipe) when the client offers it, else the first
// device of EGL_EXT_platform_device (NVIDIA's headless path).
EGLDisplay egl_display() {
  static std::once_flag once;
  static EGLDisplay display = EGL_NO_DISPLAY;
  static std::string error;
  std::call_once(once, [] {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) {
      error = "eglGetPlatformDisplayEXT is missing";
      return;
    }
    EGLDisplay d = EGL_NO_DISPLAY;
    if (has_extension(client, "EGL_MESA_platform_surfaceless"))
      d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (d != EGL_NO_DISPLAY && !eglInitialize(d, &major, &minor)) d = EGL_NO_DISPLAY;
    if (d == EGL_NO_DISPLAY && has_extension(client, "EGL_EXT_platform_device")) {
      auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
      EGLDeviceEXT devices[8];
      EGLint n = 0;
      if (query_devices && query_devices(8, devices, &n) && n > 0) {
        d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
        if (d != EGL_NO_DISPLAY && !eglInitialize(d, &major, &minor)) d = EGL_NO_DISPLAY;
      }
    }
    if (d == EGL_NO_DISPLAY) {
      error = "no surfaceless or device platform display (EGL client extensions: " +
              std::string(client ? client : "none") + ")";
      return;
    }
    display = d;
  });
  if (display == EGL_NO_DISPLAY) throw std::runtime_error("render: EGL: " + error);
  return display;
}

class EglContextImpl final : public Context {
 public:
  EglContextImpl() : display_(egl_display()) {
    if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("render: EGL: no desktop OpenGL API");
    const char* ext = eglQueryString(display_, EGL_EXTENSIONS);
    if (!has_extension(ext, "EGL_KHR_surfaceless_context"))
      throw std::runtime_error("render: EGL: the display lacks EGL_KHR_surfaceless_context");
    EGLConfig config = nullptr;
    if (!has_extension(ext, "EGL_KHR_no_config_context")) {
      const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint n = 0;
      if (!eglChooseConfig(display_, want, &config, 1, &n) || n < 1)
        throw std::runtime_error("render: EGL: no config for desktop OpenGL");
    }
    const EGLint core[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                           EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    ctx_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, core);
    core_ = ctx_ != EGL_NO_CONTEXT;
    if (!core_) {
      const EGLint compat[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
      ctx_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, compat);
    }
    if (ctx_ == EGL_NO_CONTEXT)
      throw std::runtime_error("render: EGL could not create a GL context (error 0x" + hex(eglGetError()) + ")");
    make_current();
  }
  ~EglContextImpl() override {
    if (eglGetCurrentContext() == ctx_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, ctx_);
  }
  void make_current() override {
    if (eglGetCurrentContext() == ctx_) return;
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_))
      throw std::runtime_error("render: eglMakeCurrent failed (error 0x" + hex(eglGetError()) + ")");
  }
  bool core_profile() const override { return core_; }
  std::string version() const override { return gl_string(*this, kGlVersion); }
  std::string renderer() const override { return gl_string(*this, kGlRenderer); }
  void* proc_address(const char* name) const override {
    return reinterpret_cast<void*>(eglGetProcAddress(name));  // core functions too (EGL 1.5)
  }
  ContextBackend backend() const override { return ContextBackend::EGL; }

 private:
  static std::string hex(EGLint v) {
    char b[16];
    std::snprintf(b, sizeof b, "%x", static_cast<unsigned>(v));
    return b;
  }
  EGLDisplay display_;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  bool core_ = false;
};

}  // namespace

std::unique_ptr<Context> Context::create(ContextBackend backend) {
  switch (resolve_backend(backend)) {
    case ContextBackend::OSMesa: return std::make_unique<OSMesaContextImpl>();
    case ContextBackend::EGL: return std::make_unique<EglContextImpl>();
    case ContextBackend::Default: break;
  }
  throw std::invalid_argument("render: unknown context backend");
}

}  // namespace auriga::render
