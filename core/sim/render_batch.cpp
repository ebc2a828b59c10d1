#include "core/sim/render_batch.h"

#include <algorithm>
#include <cstddef>

#include "core/common/check.h"
#include "core/sim/render_gl.h"

namespace toponav::sim {

namespace {
constexpr std::uint32_t kMinVertices = 4096;
constexpr int kMinSlots = 64;

// A new buffer of `bytes` holding the first `keep` bytes of `old` (deleted), or 0 bytes.
GLuint regrow(GLenum target, GLuint old, std::size_t keep, std::size_t bytes) {
  GLuint b = 0;
  glGenBuffers(1, &b);
  glBindBuffer(target, b);
  glBufferData(target, GLsizeiptr(bytes), nullptr, GL_DYNAMIC_DRAW);
  if (old) {
    glBindBuffer(GL_COPY_READ_BUFFER, old);
    glCopyBufferSubData(GL_COPY_READ_BUFFER, target, 0, 0, GLsizeiptr(keep));
    glDeleteBuffers(1, &old);
  }
  return b;
}
}  // namespace

SceneBuffer::SceneBuffer() {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &ibo_);
  glGenTextures(1, &slotTexture_);
  growVertices(kMinVertices);
  growSlots(kMinSlots);
}

SceneBuffer::~SceneBuffer() {
  if (slotTexture_) glDeleteTextures(1, &slotTexture_);
  const GLuint buffers[] = {vbo_, lightVbo_, ibo_, slotBuffer_};
  for (GLuint b : buffers)
    if (b) glDeleteBuffers(1, &b);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

void SceneBuffer::growVertices(std::uint32_t atLeast) {
  const std::uint32_t old = vertexCapacity_;
  const std::uint32_t cap = std::max({atLeast, 2 * old, kMinVertices});
  vbo_ = regrow(GL_ARRAY_BUFFER, vbo_, std::size_t(old) * sizeof(Vertex),
                std::size_t(cap) * sizeof(Vertex));
  lightVbo_ = regrow(GL_ARRAY_BUFFER, lightVbo_, std::size_t(old) * 2 * sizeof(float),
                     std::size_t(cap) * 2 * sizeof(float));
  vertexCapacity_ = cap;
  freeVertices(old, cap - old);
  attachAttributes();
}

void SceneBuffer::attachAttributes() {
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  const GLsizei stride = sizeof(Vertex);
  const auto at = [](std::size_t offset) { return reinterpret_cast<const void*>(offset); };
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(Vertex, pos)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(Vertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, at(offsetof(Vertex, uv)));
  glEnableVertexAttribArray(4);
  glVertexAttribIPointer(4, 2, GL_UNSIGNED_INT, stride, at(offsetof(Vertex, slot)));
  glBindBuffer(GL_ARRAY_BUFFER, lightVbo_);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  glBindVertexArray(0);
}

std::uint32_t SceneBuffer::addVertices(const std::vector<Vertex>& vertices,
                                       const std::vector<float>& light) {
  TOPONAV_ASSERT(light.size() == vertices.size() * 2);
  const std::uint32_t n = std::uint32_t(vertices.size());
  if (n == 0) return 0;
  auto it = std::find_if(freeRanges_.begin(), freeRanges_.end(),
                         [&](const auto& r) { return r.second >= n; });
  if (it == freeRanges_.end()) {
    growVertices(vertexCapacity_ + n);
    it = std::find_if(freeRanges_.begin(), freeRanges_.end(),
                      [&](const auto& r) { return r.second >= n; });
    TOPONAV_ASSERT(it != freeRanges_.end());
  }
  const std::uint32_t first = it->first, left = it->second - n;
  freeRanges_.erase(it);
  if (left > 0) freeRanges_[first + n] = left;
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferSubData(GL_ARRAY_BUFFER, GLintptr(std::size_t(first) * sizeof(Vertex)),
                  GLsizeiptr(vertices.size() * sizeof(Vertex)), vertices.data());
  setLight(first, light);
  return first;
}

void SceneBuffer::setLight(std::uint32_t first, const std::vector<float>& light) {
  if (light.empty()) return;
  TOPONAV_ASSERT(first + light.size() / 2 <= vertexCapacity_);
  glBindBuffer(GL_ARRAY_BUFFER, lightVbo_);
  glBufferSubData(GL_ARRAY_BUFFER, GLintptr(std::size_t(first) * 2 * sizeof(float)),
                  GLsizeiptr(light.size() * sizeof(float)), light.data());
}

void SceneBuffer::freeVertices(std::uint32_t first, std::uint32_t count) {
  if (count == 0) return;
  auto next = freeRanges_.lower_bound(first);
  if (next != freeRanges_.end() && next->first == first + count) {
    count += next->second;
    next = freeRanges_.erase(next);
  }
  if (next != freeRanges_.begin()) {
    auto before = std::prev(next);
    if (before->first + before->second == first) {
      before->second += count;
      return;
    }
  }
  freeRanges_[first] = count;
}

void SceneBuffer::growSlots(int atLeast) {
  const int old = slotCapacity_;
  const int cap = std::max({atLeast, 2 * old, kMinSlots});
  const std::size_t bytesPerSlot = kTexelsPerSlot * 4 * sizeof(float);
  slotBuffer_ = regrow(GL_TEXTURE_BUFFER, slotBuffer_, std::size_t(old) * bytesPerSlot,
                       std::size_t(cap) * bytesPerSlot);
  glBindTexture(GL_TEXTURE_BUFFER, slotTexture_);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, slotBuffer_);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  slotCapacity_ = cap;
}

int SceneBuffer::addSlot() {
  if (!freeSlots_.empty()) {
    const int s = freeSlots_.back();
    freeSlots_.pop_back();
    return s;
  }
  if (slotCount_ == slotCapacity_) growSlots(slotCapacity_ + 1);
  return slotCount_++;
}

void SceneBuffer::freeSlot(int slot) { freeSlots_.push_back(slot); }

void SceneBuffer::setSlot(int slot, const assets::Mat4& m, const float normalMat[9], unsigned id) {
  TOPONAV_ASSERT(slot >= 0 && slot < slotCount_);
  TOPONAV_ASSERT_MSG(id < (1u << 24), "instance id " << id << " is not exact as a float");
  float t[kTexelsPerSlot * 4];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) t[r * 4 + c] = m[std::size_t(c * 4 + r)];
    // Row r of the inverse is column r of its transpose, normalMat.
    for (int c = 0; c < 3; ++c) t[12 + r * 4 + c] = normalMat[r * 3 + c];
    t[12 + r * 4 + 3] = 0;
  }
  t[15] = float(id);
  glBindBuffer(GL_TEXTURE_BUFFER, slotBuffer_);
  glBufferSubData(GL_TEXTURE_BUFFER, GLintptr(std::size_t(slot) * sizeof(t)), sizeof(t), t);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
}

void SceneBuffer::beginFrame(const std::vector<std::uint32_t>& indices, int slotUnit) {
  glBindVertexArray(vao_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)),
               indices.data(), GL_STREAM_DRAW);
  glActiveTexture(GLenum(GL_TEXTURE0 + slotUnit));
  glBindTexture(GL_TEXTURE_BUFFER, slotTexture_);
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace toponav::sim
