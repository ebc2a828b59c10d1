#pragma once
// The off-screen framebuffer the renderer and its benchmark baseline draw into: three colour
// attachments written in one geometry pass (RGBA8 colour, R32UI instance id, R32F linear depth
// in metres) plus a 24-bit depth buffer for the depth test. Shared by both, so they clear and
// read back exactly the same formats and bytes.

#include "core/common/observation.h"

namespace toponav::sim {

class RenderTarget {
 public:
  RenderTarget() = default;
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;

  /// (Re)creates the attachments; the GL context must be current. Throws std::runtime_error if
  /// the driver reports the framebuffer incomplete.
  void resize(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

  /// Binds the framebuffer with all three draw buffers and sets the viewport.
  void bind() const;
  /// Clears colour to `sky` (linear 0..1), ids and linear depth to 0, the depth buffer to far.
  void clear(const float sky[3]) const;
  /// One glReadPixels per attachment into out.rgb / out.depth / out.ids (resized to fit, no
  /// allocation once the size is stable). Rows come out top first because the projection
  /// renders the image upside down in GL's bottom-up convention (see renderer.cpp).
  void read(Observation& out);

 private:
  void release();
  unsigned fbo_ = 0;
  unsigned colour_ = 0, ids_ = 0, depth_ = 0;  // textures
  unsigned depthBuffer_ = 0;                   // renderbuffer
  int width_ = 0, height_ = 0;
};

}  // namespace toponav::sim
