#include "gl_context.hpp"

#include <GL/osmesa.h>

#include <cstdlib>
#include <stdexcept>

namespace scooter::twin {
namespace {
constexpr int kDefaultBufferPx = 64;
}

GlContext::GlContext() {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            8,
                            OSMESA_PROFILE,
                            OSMESA_COMPAT_PROFILE,
                            0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!ctx) ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!ctx) throw std::runtime_error("[twin::GlContext] OSMesa could not create a GL context");
  context_ = ctx;
  buffer_ = std::malloc(kDefaultBufferPx * kDefaultBufferPx * 4);
  makeCurrent();
}

GlContext::~GlContext() {
  if (context_) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
  std::free(buffer_);
}

void GlContext::makeCurrent() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_, GL_UNSIGNED_BYTE,
                         kDefaultBufferPx, kDefaultBufferPx))
    throw std::runtime_error("[twin::GlContext] OSMesaMakeCurrent failed");
}

}  // namespace scooter::twin
