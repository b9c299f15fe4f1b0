// An off-screen OpenGL context: no window system, no X, no GPU.
//
// The renderer needs only "a current GL 3.3 context on this thread"; `Context` is that
// interface. The implemented backend is OSMesa (Mesa's llvmpipe); an EGL surfaceless
// backend can be added behind the same interface (OSMesa is removed from Mesa 25.1 on).
#pragma once

#include <memory>
#include <string>

namespace auriga::render {

/// Which implementation backs a context.
enum class ContextBackend { OSMesa };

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
  /// Address of a GL entry point (nullptr if unknown).
  virtual void* proc_address(const char* name) const = 0;

  /// Creates a context and makes it current. Tries a 3.3 core profile first, falls back
  /// to a compatibility profile. Throws std::runtime_error when no context can be made.
  static std::unique_ptr<Context> create(ContextBackend backend = ContextBackend::OSMesa);

 protected:
  Context() = default;
};

}  // namespace auriga::render
