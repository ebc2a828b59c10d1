#include "core/control/near_obstacles.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include "core/perception/perception.h"

namespace toponav::control {

void NearObstacles::moved(const Pose2& motion) {
  for (Vec2& p : points_) p = motion.inverseTransform(p);
}

void NearObstacles::add(const Observation& obs, const ActionSpace& actions, double minHeight,
                        double keep) {
  const Intrinsics& k = obs.intrinsics;
  if (k.width > 0 && k.height > 0 && k.fx > 0 && k.fy > 0 &&
      obs.depth.size() == static_cast<std::size_t>(k.width) * k.height) {
    const int stride = std::max(1, k.width / 128);  // about 1° per ray at 90°
    for (int v = 0; v < k.height; v += stride)
      for (int u = 0; u < k.width; u += stride) {
        const float z = obs.depth[static_cast<std::size_t>(v) * k.width + u];
        if (!(z > 0.0f) || z > keep) continue;
        double c[3];  // camera frame: x right, y down, z ahead
        perception::backProject(k, u, v, z, c);
        const double height = actions.cameraHeight - c[1];
        if (height < minHeight || height > actions.agentHeight) continue;
        points_.push_back({c[0], -c[2]});
      }
  }
  // One point per 5 cm cell, the newest first (it carries the least dead-reckoning error).
  constexpr double cell = 0.05;
  std::unordered_set<std::int64_t> seen;
  std::vector<Vec2> kept;
  for (auto it = points_.rbegin(); it != points_.rend(); ++it) {
    if (std::hypot(it->x, it->z) > keep) continue;
    const auto i = static_cast<std::int64_t>(std::floor(it->x / cell));
    const auto j = static_cast<std::int64_t>(std::floor(it->z / cell));
    if (seen.insert(i * 1000003 + j).second) kept.push_back(*it);
  }
  points_.assign(kept.rbegin(), kept.rend());
}

bool NearObstacles::blocksStep(const ActionSpace& a) const {
  const double r = a.agentRadius, reach = a.agentRadius + a.forwardStep;
  for (const Vec2& p : points_) {
    const double ahead = -p.z;
    if (ahead > 0.0 && ahead <= reach && std::fabs(p.x) <= r) return true;
  }
  return false;
}

int NearObstacles::countSide(bool left, double range) const {
  int n = 0;
  for (const Vec2& p : points_)
    if ((left ? p.x < 0.0 : p.x > 0.0) && std::hypot(p.x, p.z) <= range) ++n;
  return n;
}

}  // namespace toponav::control
