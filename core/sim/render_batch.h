#pragma once
// The GPU side of all the renderer's objects, shaped so that a frame is ONE draw call per
// shading kind: every object's vertices (in its own local frame) sit in one vertex array, each
// vertex names its object's slot and its material, the slots (model matrix, its inverse, the
// instance id) live in a buffer texture the vertex shader reads, and the frame's index list
// (the visible objects' parts at their levels of detail) is uploaded once per frame.
// A draw call costs about 2 µs on llvmpipe, and uniform changes between draws add to it: with
// one draw per part a frame of the default apartment made ~36 of them, about a tenth of the
// frame at 128 x 128.
// Vertex ranges and slots are recycled when objects are removed; the buffers grow by doubling.
// The GL context must be current for every call.

#include <cstdint>
#include <map>
#include <vector>

#include "core/assets/scene.h"

namespace toponav::sim {

class SceneBuffer {
 public:
  /// What the vertex shader reads per vertex (attributes 0-2 and 4; the light is attribute 3).
  struct Vertex {
    float pos[3];            ///< metres, object frame
    float normal[3];         ///< object frame
    float uv[2];             ///< texture coordinates
    std::uint32_t slot;      ///< the object's slot
    std::uint32_t material;  ///< RGB8 albedo, or the texture array layer
  };
  /// Texels (RGBA32F) per slot: the model matrix's rows, then its inverse's rows (w: the id).
  static constexpr int kTexelsPerSlot = 6;

  SceneBuffer();
  ~SceneBuffer();
  SceneBuffer(const SceneBuffer&) = delete;
  SceneBuffer& operator=(const SceneBuffer&) = delete;

  /// Stores vertices with their light (2 floats each); returns the index of the first.
  std::uint32_t addVertices(const std::vector<Vertex>& vertices, const std::vector<float>& light);
  void setLight(std::uint32_t first, const std::vector<float>& light);
  void freeVertices(std::uint32_t first, std::uint32_t count);

  int addSlot();
  void freeSlot(int slot);
  /// The slot's object-to-world transform (column-major), the inverse transpose of its 3 x 3
  /// (column-major) and the instance id (< 2^24, stored exactly as a float).
  void setSlot(int slot, const assets::Mat4& model, const float normalMat[9], unsigned id);

  /// Uploads the frame's indices (into the vertex array) and binds what the draws need: the
  /// vertex array and the slots' buffer texture on texture unit `slotUnit`.
  void beginFrame(const std::vector<std::uint32_t>& indices, int slotUnit);

 private:
  void growVertices(std::uint32_t atLeast);
  void growSlots(int atLeast);
  void attachAttributes();

  unsigned vao_ = 0, vbo_ = 0, lightVbo_ = 0, ibo_ = 0;
  unsigned slotBuffer_ = 0, slotTexture_ = 0;
  std::uint32_t vertexCapacity_ = 0;
  int slotCapacity_ = 0;
  std::map<std::uint32_t, std::uint32_t> freeRanges_;  // first -> count, adjacent ones merged
  std::vector<int> freeSlots_;
  int slotCount_ = 0;  // slots handed out so far (recycled ones included)
};

}  // namespace toponav::sim
