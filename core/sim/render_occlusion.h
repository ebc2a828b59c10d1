#pragma once
// Conservative occlusion culling on the CPU. Large occluders (walls) are rasterised at the
// image's own resolution with GL's pixel-centre rule, keeping the nearest inverse depth (1/z is
// affine in the image: no division per pixel). The buffer is then eroded by a pixel, so a
// sub-pixel disagreement with llvmpipe's rasteriser can only make it keep more, and reduced into
// a farthest-depth pyramid. An object is skipped only when every pixel its bounding box could
// cover holds an occluder nearer than the box's nearest point: the image is the same as without
// culling, minus the hidden rooms' triangles.

#include <cstddef>
#include <vector>

#include "core/assets/scene.h"
#include "core/common/observation.h"
#include "core/sim/render_camera.h"

namespace toponav::sim {

class OcclusionBuffer {
 public:
  /// Starts a frame: clears the buffer to "nothing in front" for this camera and image size.
  void begin(const RenderCamera& camera, const Intrinsics& k, double nearClip);
  /// Rasterises world-space triangles (9 floats each) as occluders.
  void addOccluders(const float* xyz, std::size_t triangles);
  /// Erodes and builds the pyramid; call after the last occluder, before occluded().
  void finish();
  /// True when the box is certainly hidden behind the occluders.
  bool occluded(const assets::Aabb& box) const;

 private:
  struct CameraPoint {
    double x, y, z;  // camera frame: right, down, forward
  };
  CameraPoint toCamera(const float* p) const;
  void rasterise(const CameraPoint tri[3]);

  double pos_[3] = {}, right_[3] = {}, forward_[3] = {};
  double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0, near_ = 0.05;
  int width_ = 0, height_ = 0;
  std::vector<float> inverseDepth_;  // 1/z of the nearest occluder per pixel, 0 = none
  std::vector<float> scratch_;
  std::vector<std::vector<float>> pyramid_;  // level 0: eroded inverseDepth_; then 2x2 minima
  std::vector<int> levelWidth_, levelHeight_;
  bool any_ = false;
};

}  // namespace toponav::sim
