#pragma once
// FreeSpace from one depth image: the segment from the camera's ground position to a point on
// the ground is free if, in the image columns that the agent's body sweeps along it, every ray
// between the floor at the target and the top of the body ends no nearer than the segment (or
// the floor in front of it). A point outside the field of view, or too close to the camera to
// test, is not clear: the agent cannot tell.

#include "core/common/action_space.h"
#include "core/common/json_util.h"
#include "core/common/observation.h"
#include "core/common/pose2.h"
#include "core/map/topological_map.h"

namespace toponav::map {

/// The test's own parameters; the camera height and the body's radius (its half-width swept
/// along the segment) come from the action space.
struct DepthFreeSpaceConfig {
  double agentHeight = 1.5;      ///< metres; obstacles above this do not block
  double margin = 0.1;           ///< metres; depth this much short of the expected still counts
  double minDistance = 0.3;      ///< metres; nearer targets cannot be tested (below the view)
  double floorClearance = 0.05;  ///< metres; rays that hit lower than this are the floor
};
template <class V>
void describe(V& v, DepthFreeSpaceConfig& c) {
  v("agentHeight", c.agentHeight, Range::aboveUpTo(0, 5));
  v("margin", c.margin, Range::within(0, 10));
  v("minDistance", c.minDistance, Range::within(0, 10));
  v("floorClearance", c.floorClearance, Range::within(0, 5));
}

class DepthFreeSpace : public FreeSpace {
 public:
  /// `obs` (its depth and intrinsics) must outlive this object; `cameraPose` is the estimated
  /// pose it was taken at (map frame).
  DepthFreeSpace(const Observation& obs, const Pose2& cameraPose,
                 const DepthFreeSpaceConfig& config = {}, const ActionSpace& actions = {});
  /// `from` must be the camera's position (other starts are not testable from this image).
  bool clear(const Vec2& from, const Vec2& to) const override;

 private:
  const Observation& obs_;
  Pose2 pose_;
  DepthFreeSpaceConfig config_;
  double cameraHeight_, agentRadius_;  ///< metres, from the action space
};

}  // namespace toponav::map
