#pragma once
// What the agent's camera delivers each step: the only sensor input of the agent's stack.
// Images are row-major, row 0 at the top, width × height.

#include <cstdint>
#include <vector>

namespace toponav {

/// Pinhole intrinsics in pixels. Camera frame: x right, y down, z forward (OpenCV style);
/// a pixel (u, v) with depth d back-projects to ((u - cx) d / fx, (v - cy) d / fy, d).
struct Intrinsics {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0;  ///< focal lengths, pixels
  double cx = 0, cy = 0;  ///< principal point, pixels (image centre: (w - 1) / 2)
  /// Square pixels, principal point at the image centre, horizontal field of view in radians.
  static Intrinsics fromHfov(int width, int height, double hfovRad);
};

struct Observation {
  Intrinsics intrinsics;
  std::vector<std::uint8_t> rgb;   ///< 3 bytes per pixel
  std::vector<float> depth;        ///< metres along the optical axis (z), 0 where nothing is hit
  std::vector<std::uint32_t> ids;  ///< instance id per pixel, 0 = nothing / sky
  /// Ids that are structure (walls, floors, ceilings), not objects; sorted. Like the "stuff"
  /// classes of a panoptic segmentation: the agent's object stack ignores them.
  std::vector<std::uint32_t> structureIds;
  bool collided = false;  ///< the last MoveForward hit an obstacle (bump sensor)
  int width() const { return intrinsics.width; }
  int height() const { return intrinsics.height; }
};

}  // namespace toponav
