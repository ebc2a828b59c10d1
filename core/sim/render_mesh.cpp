#include "core/sim/render_mesh.h"

#include <meshoptimizer.h>

#include <cmath>
#include <cstddef>

#include "core/common/check.h"
#include "core/sim/render_gl.h"

namespace toponav::sim {

namespace {

// Simplifies one SubMesh. Borders are locked: the neighbouring SubMesh shares them and is
// simplified separately, so moving them would open cracks.
std::vector<std::uint32_t> simplifyPart(const assets::Mesh& mesh, const std::uint32_t* indices,
                                        std::size_t count, float targetError) {
  std::vector<std::uint32_t> out(count);
  const std::size_t n =
      meshopt_simplify(out.data(), indices, count, &mesh.vertices[0].px, mesh.vertices.size(),
                       sizeof(assets::Vertex), 0, targetError, meshopt_SimplifyLockBorder, nullptr);
  out.resize(n);
  return out;
}

}  // namespace

RenderMesh::RenderMesh(const assets::Mesh& mesh, const SimplifyOptions& simplify) {
  static_assert(sizeof(assets::Vertex) == 8 * sizeof(float), "Vertex must be 8 packed floats");
  TOPONAV_ASSERT(simplify.levels >= 1);
  sourceTriangles_ = mesh.triangleCount();
  positions_.reserve(mesh.vertices.size() * 3);
  for (const auto& v : mesh.vertices) {
    positions_.insert(positions_.end(), {v.px, v.py, v.pz});
    localBounds_.add(v.px, v.py, v.pz);
  }
  for (const auto& sub : mesh.parts) {
    TOPONAV_ASSERT_MSG(sub.indexCount % 3 == 0 &&
                           std::size_t(sub.firstIndex) + sub.indexCount <= mesh.indices.size(),
                       "SubMesh [" << sub.firstIndex << ", +" << sub.indexCount
                                   << ") outside the index buffer of " << mesh.indices.size());
    for (std::uint32_t i = 0; i < sub.indexCount; ++i)
      TOPONAV_ASSERT_MSG(mesh.indices[sub.firstIndex + i] < mesh.vertices.size(),
                         "index " << mesh.indices[sub.firstIndex + i] << " >= vertex count "
                                  << mesh.vertices.size());
  }
  const bool reduce = simplify.enabled &&
                      sourceTriangles_ >= static_cast<std::size_t>(simplify.minTriangles) &&
                      !mesh.vertices.empty();
  const int levelCount = reduce ? simplify.levels : 1;
  // meshopt's errors are relative to the mesh extent; levels report metres.
  const float scale = mesh.vertices.empty()
                          ? 0.0f
                          : meshopt_simplifyScale(&mesh.vertices[0].px, mesh.vertices.size(),
                                                  sizeof(assets::Vertex));
  indices_.reserve(mesh.indices.size() * std::size_t(levelCount));
  for (int level = 0; level < levelCount; ++level) {
    const float error = reduce ? simplify.targetError * std::pow(simplify.errorStep, level) : 0;
    std::vector<Part> parts;
    for (const auto& sub : mesh.parts) {
      if (sub.indexCount == 0) continue;
      // Each level starts from the one before, so the chain only ever gets coarser.
      const std::uint32_t* src = mesh.indices.data() + sub.firstIndex;
      std::size_t count = sub.indexCount;
      if (level > 0) {
        const Part& before = levels_.back()[parts.size()];
        src = indices_.data() + before.firstIndex;
        count = before.indexCount;
      }
      std::vector<std::uint32_t> idx(src, src + count);
      if (reduce && count > 0) {
        std::vector<std::uint32_t> simpler = simplifyPart(mesh, src, count, error);
        // Keep the input unless simplification saves at least a tenth.
        if (simpler.size() * 10 <= count * 9) idx.swap(simpler);
      }
      Part p;
      p.firstIndex = static_cast<std::uint32_t>(indices_.size());
      p.indexCount = static_cast<std::uint32_t>(idx.size());
      p.material = sub.material;
      indices_.resize(indices_.size() + idx.size());
      meshopt_optimizeVertexCache(indices_.data() + p.firstIndex, idx.data(), idx.size(),
                                  mesh.vertices.size());
      parts.push_back(p);
    }
    // A level that saves nothing over the one before is dropped (and so are the rest).
    if (level > 0) {
      std::size_t before = 0, now = 0;
      for (const auto& p : levels_.back()) before += p.indexCount;
      for (const auto& p : parts) now += p.indexCount;
      if (now * 10 > before * 9) {
        indices_.resize(parts.empty() ? indices_.size() : parts.front().firstIndex);
        break;
      }
    }
    levels_.push_back(std::move(parts));
    errors_.push_back(error * scale);
  }

  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.vertices.size() * sizeof(assets::Vertex)),
               mesh.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &ibo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices_.size() * sizeof(std::uint32_t)),
               indices_.data(), GL_STATIC_DRAW);
  const GLsizei stride = sizeof(assets::Vertex);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(offsetof(assets::Vertex, px)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(offsetof(assets::Vertex, nx)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(offsetof(assets::Vertex, u)));
  glBindVertexArray(0);
}

RenderMesh::~RenderMesh() {
  if (ibo_) glDeleteBuffers(1, &ibo_);
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

void RenderMesh::bind() const { glBindVertexArray(vao_); }

int RenderMesh::levelFor(float maxError) const {
  int level = 0;
  while (level + 1 < levels() && errors_[std::size_t(level) + 1] <= maxError) ++level;
  return level;
}

std::size_t RenderMesh::triangles(int level) const {
  std::size_t n = 0;
  for (const auto& p : parts(level)) n += p.indexCount / 3;
  return n;
}

void RenderMesh::appendTriangles(const Part& part, const assets::Mat4& m,
                                 std::vector<float>& out) const {
  for (std::uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; ++i) {
    const float* p = &positions_[std::size_t(indices_[i]) * 3];
    for (int r = 0; r < 3; ++r)
      out.push_back(m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
  }
}

}  // namespace toponav::sim
