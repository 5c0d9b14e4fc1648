#pragma once
// An OSMesa GL context made current on the calling thread (before mjr_makeContext, as MuJoCo
// 2.2 loads GL lazily).

namespace scooter::twin {

class GlContext {
 public:
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  /// Makes this context current on the calling thread.
  void makeCurrent();

 private:
  void* context_ = nullptr;  // OSMesaContext
  void* buffer_ = nullptr;   // the (tiny) default framebuffer; rendering goes off-screen
};

}  // namespace scooter::twin
