#pragma once
// The camera of one frame: view-projection matrix consistent with Intrinsics (a pixel (u, v)
// with depth d back-projects to ((u - cx) d / fx, (v - cy) d / fy, d), x right, y down,
// z forward), the optical axis for linear depth, and the frustum planes for culling.
// The projection flips y, so GL's bottom-up row 0 holds the image's top row and read-back
// needs no row flip.

#include "core/assets/scene.h"
#include "core/common/observation.h"
#include "core/common/pose2.h"

namespace toponav::sim {

struct RenderCamera {
  /// Camera at (pose.x, height, pose.z), yaw pose.yaw(), pitch 0, y up.
  RenderCamera(const Intrinsics& k, double nearClip, double farClip, const Pose2& pose,
               double height);

  /// False when the box lies entirely outside one frustum plane (conservative).
  bool intersects(const assets::Aabb& box) const;

  float viewProj[16];  ///< column-major, world → clip
  float position[3];   ///< metres, world
  float forward[3];    ///< unit optical axis (camera z), world
  float right[3];      ///< unit camera x, world (camera y is world -y)
  float planes[6][4];  ///< a x + b y + c z + d >= 0 inside
};

}  // namespace toponav::sim
