#pragma once
// The rendering backend behind a small interface (DESIGN.md convention 3, like habitat-sim's
// WindowlessContext): an OSMesa OpenGL 3.3+ core-profile context with its own small backing
// buffer and no window system. Renderers draw into framebuffer objects of their own, so the
// backing buffer's size does not limit the image size.

#include <cstdint>
#include <string>
#include <vector>

namespace toponav::sim {

class OffscreenContext {
 public:
  /// Creates the context and makes it current on the calling thread. Throws std::runtime_error
  /// with the reason when OSMesa cannot provide a 3.3 core-profile context.
  explicit OffscreenContext(int width = 1, int height = 1);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  /// Binds the context to the calling thread (cheap when it is already current). Throws
  /// std::runtime_error if OSMesa refuses.
  void makeCurrent();
  bool isCurrent() const;

  int width() const { return width_; }
  int height() const { return height_; }
  /// GL_VERSION and GL_RENDERER as reported by the driver, e.g. "4.5 (Core Profile) Mesa 22.3.6".
  const std::string& glVersion() const { return version_; }

 private:
  void* context_ = nullptr;  // OSMesaContext; kept opaque so GL headers stay out of this header
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> buffer_;  // RGBA8 backing buffer OSMesa requires
  std::string version_, renderer_;
};

}  // namespace toponav::sim
