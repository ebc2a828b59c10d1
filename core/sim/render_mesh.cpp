#include "core/sim/render_mesh.h"

#include <meshoptimizer.h>

#include <cmath>
#include <cstddef>

#include "core/common/check.h"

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

// Mesh parts are built by the asset loader, which checks its input: a bad one is a bug.
void assertPartsInRange(const assets::Mesh& mesh) {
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
}

// One copy of each vertex per part that uses it (all levels of a part share them), so that a
// vertex carries its part's material; `indices` are renumbered to the copies.
void splitVerticesByPart(const assets::Mesh& mesh,
                         const std::vector<std::vector<RenderMesh::Part>>& levels,
                         std::vector<std::uint32_t>& indices, std::vector<assets::Vertex>& vertices,
                         std::vector<int>& vertexMaterial) {
  std::vector<int> owner(mesh.vertices.size(), -1);
  std::vector<std::uint32_t> copyOf(mesh.vertices.size(), 0);
  const std::size_t partCount = levels.empty() ? 0 : levels.front().size();
  for (std::size_t j = 0; j < partCount; ++j)
    for (const auto& level : levels) {
      const RenderMesh::Part& part = level[j];
      for (std::uint32_t i = part.firstIndex; i < part.firstIndex + part.indexCount; ++i) {
        const std::uint32_t v = indices[i];
        if (owner[v] != int(j)) {
          owner[v] = int(j);
          copyOf[v] = std::uint32_t(vertices.size());
          vertices.push_back(mesh.vertices[v]);
          vertexMaterial.push_back(part.material);
        }
        indices[i] = copyOf[v];
      }
    }
}

}  // namespace

RenderMesh::RenderMesh(const assets::Mesh& mesh, const SimplifyOptions& simplify) {
  static_assert(sizeof(assets::Vertex) == 8 * sizeof(float), "Vertex must be 8 packed floats");
  TOPONAV_ASSERT(simplify.levels >= 1);
  sourceTriangles_ = mesh.triangleCount();
  for (const auto& v : mesh.vertices) localBounds_.add(v.px, v.py, v.pz);
  assertPartsInRange(mesh);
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

  splitVerticesByPart(mesh, levels_, indices_, vertices_, vertexMaterial_);
}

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
    const assets::Vertex& v = vertices_[indices_[i]];
    for (int r = 0; r < 3; ++r)
      out.push_back(m[r] * v.px + m[4 + r] * v.py + m[8 + r] * v.pz + m[12 + r]);
  }
}

}  // namespace toponav::sim
