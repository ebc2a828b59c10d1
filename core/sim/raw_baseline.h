#pragma once
// The benchmark baseline for the renderer ("raw buffer limit"): the very triangles a Renderer
// would draw for a frame (after culling, simplification and glass skipping, in world space)
// in ONE indexed vertex buffer with one vertex per distinct position, drawn in one call with a
// position-only shader that writes a constant colour, a constant id and linear depth into the
// same three-target framebuffer, at the same resolution, read back with the same three
// glReadPixels. The renderer's frame time divided by this one's measures what finding the
// visible objects, materials, draws and shading cost on top.
// (Until the renderer rework the buffer was not indexed: three vertices per triangle made the
// "limit" 4-8 % slower than it need be at 128 x 128, flattering the ratio.)

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/common/observation.h"
#include "core/common/pose2.h"
#include "core/sim/render_camera.h"
#include "core/sim/render_target.h"

namespace toponav::sim {

class Renderer;

class RawTriangleBaseline {
 public:
  /// Shares the renderer's GL context; the renderer must outlive the baseline.
  explicit RawTriangleBaseline(Renderer& renderer);
  ~RawTriangleBaseline();
  RawTriangleBaseline(const RawTriangleBaseline&) = delete;
  RawTriangleBaseline& operator=(const RawTriangleBaseline&) = delete;

  /// Collects and uploads the frame's triangles (not part of the timed work).
  void prepare(const Pose2& pose, double cameraHeight);
  /// Clears, draws the buffer in one call and reads back: the timed part.
  void draw(Observation& out);
  std::size_t triangleCount() const { return triangles_; }

 private:
  Renderer& renderer_;
  RenderTarget target_;
  RenderCamera camera_;
  unsigned program_ = 0, vao_ = 0, vbo_ = 0, ibo_ = 0;
  int uViewProj_ = -1, uCamPos_ = -1, uCamForward_ = -1;
  std::size_t triangles_ = 0;
  std::vector<float> xyz_;              // the frame's triangles, 9 floats each
  std::vector<float> vertices_;         // distinct positions, 3 floats each
  std::vector<std::uint32_t> indices_;  // 3 per triangle
};

}  // namespace toponav::sim
