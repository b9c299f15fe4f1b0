#include "auriga/render/context.hpp"

#include <stdexcept>
#include <vector>

#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/gl.h>

namespace auriga::render {
namespace {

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
    if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx_);
  }
  void make_current() override {
    if (OSMesaGetCurrentContext() == ctx_) return;
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 4, 4))
      throw std::runtime_error("render: OSMesaMakeCurrent failed");
  }
  bool core_profile() const override { return core_; }
  std::string version() const override { return gl_string(GL_VERSION); }
  std::string renderer() const override { return gl_string(GL_RENDERER); }
  void* proc_address(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }

 private:
  static std::string gl_string(GLenum e) {
    const auto* s = reinterpret_cast<const char*>(glGetString(e));
    return s ? s : "";
  }
  OSMesaContext ctx_ = nullptr;
  bool core_ = false;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<Context> Context::create(ContextBackend backend) {
  switch (backend) {
    case ContextBackend::OSMesa:
      return std::make_unique<OSMesaContextImpl>();
  }
  throw std::invalid_argument("render: unknown context backend");
}

}  // namespace auriga::render
