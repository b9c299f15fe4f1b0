// An off-screen OpenGL context: no window system, no X.
//
// The renderer needs only "a current GL 3.3 context on this thread"; `Context` is that
// interface, with two backends: OSMesa (Mesa's llvmpipe in the process; removed from Mesa
// 25.1 on) and EGL (surfaceless platform: Mesa's llvmpipe here, a GPU's driver where a render
// node exists; else EGL's device platform, which is how NVIDIA's driver offers headless GL).
// The renderer calls GL only through `proc_address`, so each backend's own entry points are
// used and no GL library's functions are linked directly.
#pragma once

#include <memory>
#include <string>

namespace auriga::render {

/// Which implementation backs a context. Default: the environment variable AURIGA_GL
/// (`osmesa` or `egl`) when set, else OSMesa.
enum class ContextBackend { Default, OSMesa, EGL };

/// The backend Default stands for (others map to themselves). Throws std::invalid_argument
/// when AURIGA_GL holds something else than osmesa or egl.
ContextBackend resolve_backend(ContextBackend backend);
/// "osmesa" or "egl" (Default is resolved first).
std::string backend_name(ContextBackend backend);

/// An RAII off-screen GL context. One per thread: a context is current on the thread
/// that created it (or last called make_current) and must not be shared between threads.
class Context {
 public:
  virtual ~Context() = default;
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  /// Makes this context current on the calling thread.
  virtual void make_current() = 0;
  /// True for a core-profile context (false: compatibility profile fallback).
  virtual bool core_profile() const = 0;
  /// GL_VERSION and GL_RENDERER strings.
  virtual std::string version() const = 0;
  virtual std::string renderer() const = 0;
  /// Address of a GL entry point, core or extension (nullptr if unknown).
  virtual void* proc_address(const char* name) const = 0;
  /// The backend that made it (never Default).
  virtual ContextBackend backend() const = 0;

  /// Creates a context and makes it current. Tries a 3.3 core profile first, falls back
  /// to a compatibility profile. Throws std::runtime_error when no context can be made.
  static std::unique_ptr<Context> create(ContextBackend backend = ContextBackend::Default);

 protected:
  Context() = default;
};

}  // namespace auriga::render
