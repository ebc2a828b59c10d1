#pragma once
// Depth images of boxes on a flat floor, ray-cast analytically, for the map tests: the ground
// truth a test constructs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/common/observation.h"
#include "core/common/pose2.h"

namespace toponav::test {

constexpr double kCamH = 1.25;

/// An axis-aligned box on the floor, in the camera's ground frame (x right, z forward), metres.
struct Box {
  double x0, x1, z0, z1, height;
};

/// Depth image of a flat floor at kCamH below the camera plus boxes, ray-cast analytically:
/// the ray of pixel (u, v) at depth t is the camera point (a t, b t, t). The floor is missing
/// over `holes` (their x and z spans; a ray through one hits nothing, as in the void).
inline Observation render(int size, const std::vector<Box>& boxes,
                          const std::vector<Box>& holes = {}) {
  Observation o;
  o.intrinsics = Intrinsics::fromHfov(size, size, deg2rad(90.0));
  const Intrinsics& k = o.intrinsics;
  o.depth.assign(static_cast<std::size_t>(size) * size, 0.0f);
  const double inf = std::numeric_limits<double>::infinity();
  for (int v = 0; v < size; ++v) {
    for (int u = 0; u < size; ++u) {
      const double a = (u - k.cx) / k.fx, b = (v - k.cy) / k.fy;
      double best = b > 0 ? kCamH / b : inf;  // the floor
      for (const Box& h : holes)
        if (best < inf && a * best >= h.x0 && a * best <= h.x1 && best >= h.z0 && best <= h.z1)
          best = inf;
      for (const Box& bx : boxes) {
        // Slabs in t: x = a t, y = b t (down; the box spans y in [kCamH - height, kCamH]), z = t.
        double lo = bx.z0, hi = bx.z1;
        auto slab = [&](double slope, double s0, double s1) {
          if (slope == 0.0) {
            if (s0 > 0.0 || s1 < 0.0) hi = -inf;
            return;
          }
          const double t0 = s0 / slope, t1 = s1 / slope;
          lo = std::max(lo, std::min(t0, t1));
          hi = std::min(hi, std::max(t0, t1));
        };
        slab(a, bx.x0, bx.x1);
        slab(b, kCamH - bx.height, kCamH);
        if (lo <= hi && lo > 0.0) best = std::min(best, lo);
      }
      if (best < 10.0) o.depth[static_cast<std::size_t>(v) * size + u] = static_cast<float>(best);
    }
  }
  return o;
}

}  // namespace toponav::test
