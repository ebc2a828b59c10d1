#pragma once
// Object observations from the instance mask and depth (DESIGN.md data flow, step 2): for every
// visible object its mask, bounding box, an RGB patch and a robust 3D point in the camera frame.
// Object ids and masks come from the simulator, as in the paper; detection is out of scope.

#include <cstdint>
#include <vector>

#include "core/common/json_util.h"
#include "core/common/observation.h"

namespace toponav::perception {

struct PerceptionConfig {
  int minPixels = 40;      ///< pixels; smaller masks are ignored (too far or barely visible)
  int patchSize = 64;      ///< pixels, square RGB patch side
  double maxDepth = 10.0;  ///< metres; mask pixels without depth or beyond are not used for 3D
};
template <class V>
void describe(V& v, PerceptionConfig& c) {
  v("minPixels", c.minPixels, Range::within(0, 16777216));
  v("patchSize", c.patchSize, Range::within(1, 1024));
  v("maxDepth", c.maxDepth, Range::within(0, 100));
}

struct BoundingBox {
  int x0 = 0, y0 = 0;  ///< first column / row, pixels
  int x1 = 0, y1 = 0;  ///< one past the last column / row, pixels
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  int area() const { return width() * height(); }
};

struct ObjectObservation {
  std::uint32_t id = 0;
  int pixels = 0;  ///< mask size, pixels
  BoundingBox box;
  std::vector<std::uint8_t> patch;  ///< patchSize² RGB, the bounding box resized
  /// Median of the mask's back-projected points, camera frame (x right, y down, z forward), m.
  double point[3] = {0, 0, 0};
  bool hasPoint = false;       ///< at least one mask pixel had valid depth
  bool touchesBorder = false;  ///< the mask reaches the image edge (object cut off)
};

/// Every object visible with at least minPixels pixels, by increasing id. Ids listed in
/// obs.structureIds (walls, floors, ceilings) are not objects.
std::vector<ObjectObservation> perceive(const Observation& obs, const PerceptionConfig& cfg = {});

/// Back-projects pixel (u, v) with depth d (camera frame, metres).
void backProject(const Intrinsics& k, double u, double v, double d, double out[3]);

}  // namespace toponav::perception
