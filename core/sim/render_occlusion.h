#pragma once
// Conservative occlusion culling on the CPU. Large occluders (walls) are rasterised with GL's
// pixel-centre rule into a buffer of square cells (one or more pixels each), keeping per cell
// the nearest inverse depth that covers ALL its pixel centres (1/z is affine in the image: no
// division per pixel), then reduced into a farthest-depth pyramid. An object is skipped only
// when every pixel its bounding box could cover holds an occluder nearer than the box's nearest
// point, so the image is the same as without culling.
// Against llvmpipe's fixed-point rasteriser disagreeing at an edge, an occluder's outline edges
// are pulled in by 1/64 pixel (far more than GL's 1/256-pixel vertex snapping); edges shared by
// two of its triangles are not, since GL leaves no gap there either. Coplanar triangle pairs
// that form a convex quad are rasterised as one polygon: with cells of several pixels, a seam
// inside a wall would otherwise leave the cells along it uncovered.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/assets/scene.h"
#include "core/common/observation.h"
#include "core/sim/render_camera.h"

namespace toponav::sim {

/// A convex planar occluder: a triangle or a quad, world space, with outline flags per edge.
struct OccluderPolygon {
  std::array<std::array<float, 3>, 4> p{};  ///< metres, world; the first `count` are used
  std::uint8_t count = 3;                   ///< 3 or 4 vertices
  std::uint8_t outline = 0;                 ///< bit e: edge p[e] -> p[e+1] is on the mesh's outline
};

/// For triangles given as 9 floats each: bit e of mask t is set when edge e (vertex e to
/// vertex e+1) of triangle t is an outline edge, i.e. no other triangle has the same edge.
std::vector<std::uint8_t> outlineEdges(const std::vector<float>& xyz);

/// The occluder polygons of a triangle mesh (9 floats per triangle): its triangles, with pairs
/// that share an inner edge, lie in one plane (within 10 µm) and form a convex quad merged.
std::vector<OccluderPolygon> occluderPolygons(const std::vector<float>& xyz);

class OcclusionBuffer {
 public:
  /// Starts a frame: clears the buffer to "nothing in front" for this camera and image size.
  /// Cells are cellPixels x cellPixels pixels (a power of two); a cell counts as covered only
  /// where one polygon covers all its pixel centres.
  void begin(const RenderCamera& camera, const Intrinsics& k, double nearClip, int cellPixels = 1);
  /// Rasterises world-space occluder polygons.
  void addOccluders(const std::vector<OccluderPolygon>& polygons);
  /// Builds the pyramid; call after the last occluder, before occluded().
  void finish();
  /// True when the box is certainly hidden behind the occluders.
  bool occluded(const assets::Aabb& box) const;

 private:
  struct CameraPoint {
    double x, y, z;  // camera frame: right, down, forward
  };
  CameraPoint toCamera(const float* p) const;
  /// A convex polygon of n <= 5 vertices in front of the near plane; outline[i] for edge i.
  void rasterise(const CameraPoint* poly, int n, const bool* outline);

  double pos_[3] = {}, right_[3] = {}, forward_[3] = {};
  double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0, near_ = 0.05;
  int width_ = 0, height_ = 0;  // pixels
  int shift_ = 0;               // log2 of the cell size in pixels
  // Level 0: 1/z of the nearest occluder per cell (0 = none); then minima over 2 x 2 cells.
  std::vector<std::vector<float>> pyramid_;
  std::vector<int> levelWidth_, levelHeight_;
  bool any_ = false;
};

}  // namespace toponav::sim
