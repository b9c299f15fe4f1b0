// The GL entry points the renderer calls, loaded from the current context's backend
// (OSMesaGetProcAddress or eglGetProcAddress). Nothing in render/ links a GL library's
// functions directly: libOSMesa and libOpenGL both export gl* symbols, and only the
// backend that made the context knows where its functions are (on a GPU: the vendor's).
#pragma once

#define GL_GLEXT_PROTOTYPES  // declarations only: their types are taken with decltype
#include <GL/gl.h>
#include <GL/glext.h>

#include <stdexcept>
#include <string>

#define AURIGA_GL_FUNCTIONS(X)                                                                          \
  X(ActiveTexture) X(AttachShader) X(BindBuffer) X(BindFramebuffer) X(BindRenderbuffer) X(BindTexture)   \
  X(BindVertexArray) X(BlitFramebuffer) X(BufferData) X(CheckFramebufferStatus) X(Clear)                 \
  X(ClearBufferuiv) X(ClearColor) X(CompileShader) X(CreateProgram) X(CreateShader) X(DeleteBuffers)     \
  X(DeleteFramebuffers) X(DeleteProgram) X(DeleteRenderbuffers) X(DeleteShader) X(DeleteTextures)        \
  X(DeleteVertexArrays) X(Disable) X(DrawArrays) X(Enable) X(EnableVertexAttribArray) X(Finish)          \
  X(FramebufferRenderbuffer) X(GenBuffers) X(GenFramebuffers) X(GenRenderbuffers) X(GenTextures)         \
  X(GenVertexArrays) X(GenerateMipmap) X(GetError) X(GetIntegerv) X(GetProgramInfoLog) X(GetProgramiv)   \
  X(GetShaderInfoLog) X(GetShaderiv) X(GetString) X(GetUniformLocation) X(LinkProgram)                   \
  X(MultiDrawArrays) X(PixelStorei) X(PolygonOffset) X(ReadPixels) X(RenderbufferStorage)                \
  X(RenderbufferStorageMultisample) X(ShaderSource) X(TexImage2D) X(TexParameterf) X(TexParameteri)      \
  X(TexSubImage2D) X(Uniform1f) X(Uniform1i) X(Uniform1ui) X(Uniform2f) X(Uniform3f) X(Uniform4f)        \
  X(UniformMatrix4fv) X(UseProgram) X(VertexAttribIPointer) X(VertexAttribPointer) X(Viewport)

namespace auriga::render::detail {

/// One pointer per GL function, named without the gl prefix: gl.DrawArrays(...).
struct GlApi {
#define AURIGA_GL_MEMBER(name) decltype(&::gl##name) name = nullptr;
  AURIGA_GL_FUNCTIONS(AURIGA_GL_MEMBER)
#undef AURIGA_GL_MEMBER

  /// Fills every pointer from `lookup(name)`; throws std::runtime_error naming a missing one.
  template <class Lookup>
  void load(Lookup&& lookup) {
#define AURIGA_GL_LOAD(name)                                                              \
  name = reinterpret_cast<decltype(name)>(lookup("gl" #name));                            \
  if (!name) throw std::runtime_error("render: the GL context has no entry point gl" #name);
    AURIGA_GL_FUNCTIONS(AURIGA_GL_LOAD)
#undef AURIGA_GL_LOAD
  }
};

}  // namespace auriga::render::detail
