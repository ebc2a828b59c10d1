#pragma once
// Conservative occlusion culling on the CPU. Large occluders (walls) are rasterised at the
// image's own resolution with GL's pixel-centre rule, keeping the nearest inverse depth (1/z is
// affine in the image: no division per pixel), then reduced into a farthest-depth pyramid. An
// object is skipped only when every pixel its bounding box could cover holds an occluder nearer
// than the box's nearest point, so the image is the same as without culling.
// Against llvmpipe's fixed-point rasteriser disagreeing at an edge, an occluder's outline edges
// are pulled in by 1/64 pixel (far more than GL's 1/256-pixel vertex snapping); edges shared by
// two of its triangles are not, since GL leaves no gap there either.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/assets/scene.h"
#include "core/common/observation.h"
#include "core/sim/render_camera.h"

namespace toponav::sim {

/// For triangles given as 9 floats each: bit e of mask t is set when edge e (vertex e to
/// vertex e+1) of triangle t is an outline edge, i.e. no other triangle has the same edge.
std::vector<std::uint8_t> outlineEdges(const std::vector<float>& xyz);

class OcclusionBuffer {
 public:
  /// Starts a frame: clears the buffer to "nothing in front" for this camera and image size.
  void begin(const RenderCamera& camera, const Intrinsics& k, double nearClip);
  /// Rasterises world-space triangles (9 floats each) with their outlineEdges() masks.
  void addOccluders(const float* xyz, const std::uint8_t* outline, std::size_t triangles);
  /// Builds the pyramid; call after the last occluder, before occluded().
  void finish();
  /// True when the box is certainly hidden behind the occluders.
  bool occluded(const assets::Aabb& box) const;

 private:
  struct CameraPoint {
    double x, y, z;  // camera frame: right, down, forward
  };
  CameraPoint toCamera(const float* p) const;
  void rasterise(const CameraPoint tri[3], const bool outline[3]);

  double pos_[3] = {}, right_[3] = {}, forward_[3] = {};
  double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0, near_ = 0.05;
  int width_ = 0, height_ = 0;
  // Level 0: 1/z of the nearest occluder per pixel (0 = none); then minima over 2 x 2 cells.
  std::vector<std::vector<float>> pyramid_;
  std::vector<int> levelWidth_, levelHeight_;
  bool any_ = false;
};

}  // namespace toponav::sim
