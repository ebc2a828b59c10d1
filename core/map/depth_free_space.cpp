#include "core/map/depth_free_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/common/check.h"

namespace toponav::map {

// The body swept along the segment is a box in segment coordinates: along s ∈ [0, d], across
// l ∈ [-agentRadius, agentRadius], height h ∈ [floorClearance, agentHeight]. It is convex and
// holds the camera, so every pixel's ray stays inside it up to one exit depth; a return nearer
// than that exit (less the margin) is an obstacle inside the box. Rays that reach the floor
// clearance leave through the bottom before the floor, so the floor itself never blocks.
//
// A ray through pixel (u, v) at optical-axis depth z is at camera point (a z, b z, z) with
// a = (u - cx) / fx, b = (v - cy) / fy; its ground point in the camera's ground frame (x right,
// z forward) is (a z, z) and its height cameraHeight - b z.

DepthFreeSpace::DepthFreeSpace(const Observation& obs, const Pose2& cameraPose,
                               const DepthFreeSpaceConfig& config, const ActionSpace& actions)
    : obs_(obs),
      pose_(cameraPose),
      config_(config),
      cameraHeight_(actions.cameraHeight),
      agentRadius_(actions.agentRadius) {}

bool DepthFreeSpace::clear(const Vec2& from, const Vec2& to) const {
  TOPONAV_ASSERT_MSG(std::hypot(from.x - pose_.x(), from.z - pose_.z()) < 1e-6,
                     "DepthFreeSpace tests segments from the camera only");
  const Intrinsics& k = obs_.intrinsics;
  const int w = k.width, h = k.height;
  if (w <= 0 || h <= 0 || k.fx <= 0 || k.fy <= 0) return false;
  if (obs_.depth.size() != static_cast<std::size_t>(w) * h) return false;

  // Pose2 local frame: x right, z backward; the camera looks along local -z.
  const Vec2 local = pose_.inverseTransform(to);
  const double tx = local.x, tz = -local.z;  // right, forward
  const double d = std::hypot(tx, tz);
  if (tz <= 0.0 || d < config_.minDistance) return false;
  const double dirX = tx / d, dirZ = tz / d;  // along the segment
  const double perpX = dirZ, perpZ = -dirX;   // across it, to its right
  const double r = agentRadius_;

  // The body's far edges must be in view, or the agent cannot tell.
  const double ex[2] = {tx + r * perpX, tx - r * perpX};
  const double ez[2] = {tz + r * perpZ, tz - r * perpZ};
  double uMin = k.cx + k.fx * tx / tz, uMax = uMin;
  for (int i = 0; i < 2; ++i) {
    if (ez[i] <= 0.0) return false;
    const double u = k.cx + k.fx * ex[i] / ez[i];
    uMin = std::min(uMin, u);
    uMax = std::max(uMax, u);
  }
  if (uMin < -0.5 || uMax > w - 0.5) return false;

  const double camH = cameraHeight_;
  const double below = camH - config_.floorClearance;  // drop to the bottom face, metres
  const double above = config_.agentHeight - camH;     // rise to the top face, metres
  // Per column: where its vertical fan leaves the box through the far end or a side, and the
  // depth within which a return would lie inside the agent's own body (it cannot be there).
  std::vector<double> colExit(w, 0.0), colBody(w, 0.0);
  int u0 = w, u1 = -1;  // the columns worth reading
  for (int u = 0; u < w; ++u) {
    const double a = (u - k.cx) / k.fx;
    const double sigma = a * dirX + dirZ;  // along-segment metres per metre of depth
    if (sigma <= 0.0) continue;            // the ray leaves backwards at once
    const double lambda = a * perpX + perpZ;
    colExit[u] = d / sigma;
    if (lambda != 0.0) colExit[u] = std::min(colExit[u], r / std::abs(lambda));
    colBody[u] = r / std::sqrt(1.0 + a * a);
    if (colExit[u] - config_.margin > colBody[u]) u0 = std::min(u0, u), u1 = u;
  }
  for (int v = 0; v < h; ++v) {
    const double b = (v - k.cy) / k.fy;
    double rowExit = std::numeric_limits<double>::infinity();
    if (b > 0.0 && below > 0.0) rowExit = below / b;
    if (b < 0.0 && above > 0.0) rowExit = above / -b;
    if (rowExit <= config_.margin) continue;
    const float* row = obs_.depth.data() + static_cast<std::size_t>(v) * w;
    for (int u = u0; u <= u1; ++u) {
      const double limit = std::min(colExit[u], rowExit) - config_.margin;
      const float z = row[u];
      // 0: nothing hit; NaN compares false.
      if (z > 0.0f && z < limit && z >= colBody[u]) return false;
    }
  }
  return true;
}

}  // namespace toponav::map
