#include "core/sim/offscreen_context.h"

#include <GL/osmesa.h>

#include <stdexcept>

#include "core/sim/render_gl.h"

namespace toponav::sim {

OffscreenContext::OffscreenContext(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1)
    throw std::runtime_error("OSMesa: invalid backing buffer size " + std::to_string(width) + "x" +
                             std::to_string(height));
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx)
    throw std::runtime_error(
        "OSMesa: OSMesaCreateContextAttribs failed to create an OpenGL 3.3 core-profile context "
        "(is libOSMesa built with gallium llvmpipe?)");
  context_ = ctx;
  buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(ctx, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(ctx);
    context_ = nullptr;
    throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed for a " + std::to_string(width) +
                             "x" + std::to_string(height) + " RGBA buffer");
  }
  const auto str = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  version_ = str(GL_VERSION);
  renderer_ = str(GL_RENDERER);
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx);
    context_ = nullptr;
    throw std::runtime_error("OSMesa: the context offers OpenGL " + version_ +
                             ", the renderer needs 3.3 core");
  }
}

OffscreenContext::~OffscreenContext() {
  if (!context_) return;
  auto* ctx = static_cast<OSMesaContext>(context_);
  if (OSMesaGetCurrentContext() == ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(ctx);
}

bool OffscreenContext::isCurrent() const {
  return context_ && OSMesaGetCurrentContext() == static_cast<OSMesaContext>(context_);
}

void OffscreenContext::makeCurrent() {
  if (isCurrent()) return;
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                         width_, height_))
    throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed");
}

}  // namespace toponav::sim
