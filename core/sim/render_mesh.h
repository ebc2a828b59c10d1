#pragma once
// One object's geometry for the renderer, on the CPU: its vertices and a chain of levels of
// detail. Level 0 is the mesh simplified to `targetError`, each further level allows
// `errorStep` times more; every SubMesh is simplified on its own with meshoptimizer, so
// material seams stay put (uv seams inside a SubMesh are kept by meshopt). A vertex belongs to
// one part only (corners shared by two SubMeshes are copied), so it can carry the part's
// material into the shared vertex buffer (render_batch.h). The drawn triangles in world space
// also serve occlusion culling and the raw-triangle baseline.

#include <cstdint>
#include <vector>

#include "core/assets/scene.h"

namespace toponav::sim {

struct SimplifyOptions {
  bool enabled = true;
  float targetError = 0.01f;  ///< level 0, fraction of the mesh extent
  int minTriangles = 500;     ///< meshes with fewer triangles are kept as they are
  int levels = 3;             ///< levels of detail, >= 1
  float errorStep = 4.0f;     ///< error factor from one level to the next
};

class RenderMesh {
 public:
  struct Part {
    std::uint32_t firstIndex = 0;  ///< into the index buffer
    std::uint32_t indexCount = 0;  ///< multiple of 3
    int material = 0;              ///< index into Scene::materials
  };

  RenderMesh(const assets::Mesh& mesh, const SimplifyOptions& simplify);

  int levels() const { return static_cast<int>(levels_.size()); }
  /// The parts of one level, in SubMesh order (empty SubMeshes are left out); their indices
  /// point into vertices().
  const std::vector<Part>& parts(int level = 0) const { return levels_[std::size_t(level)]; }
  /// Geometric error of a level, metres in the local frame (0 for the unsimplified mesh).
  float levelError(int level) const { return errors_[std::size_t(level)]; }
  /// The coarsest level whose error is at most `maxError` metres (level 0 at least).
  int levelFor(float maxError) const;
  std::size_t triangles(int level = 0) const;
  const assets::Aabb& localBounds() const { return localBounds_; }

  /// Appends the part's triangles, transformed to world space by `m`, as 9 floats each.
  void appendTriangles(const Part& part, const assets::Mat4& m, std::vector<float>& out) const;

  const std::vector<assets::Vertex>& vertices() const { return vertices_; }   ///< local frame
  const std::vector<int>& vertexMaterial() const { return vertexMaterial_; }  ///< per vertex
  const std::vector<std::uint32_t>& indices() const { return indices_; }      ///< all levels

 private:
  std::vector<std::vector<Part>> levels_;
  std::vector<float> errors_;
  std::vector<assets::Vertex> vertices_;
  std::vector<int> vertexMaterial_;
  std::vector<std::uint32_t> indices_;  // all levels, one after the other
  std::size_t sourceTriangles_ = 0;
  assets::Aabb localBounds_;
};

}  // namespace toponav::sim
