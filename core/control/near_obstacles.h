#pragma once
// What the depth images of the last steps showed round the body, in the agent's own frame, for
// the controller's depth stop (issue 22, ours). A camera of 90° field of view sees nothing
// lower than cameraHeight − d at a distance d: a table's edge it looked at from two metres away
// is out of view by the time the body touches it. So returns are kept and carried along by the
// commanded motion (a bumped step moved nothing), for a few metres round the body, where a few
// steps of dead reckoning are far more precise than the obstacles are large.

#include <cstddef>
#include <vector>

#include "core/common/action_space.h"
#include "core/common/observation.h"
#include "core/common/pose2.h"

namespace toponav::control {

class NearObstacles {
 public:
  void clear() { points_.clear(); }
  /// The body moved by `motion` (its new frame in its old one): the kept points move the other way.
  void moved(const Pose2& motion);
  /// Adds the frame's returns that lie between `minHeight` and the body's height above the
  /// floor and within `keep` metres (camera on the body's axis), then drops what lies farther
  /// than `keep` and keeps one point per 5 cm cell.
  void add(const Observation& obs, const ActionSpace& actions, double minHeight, double keep);
  /// Whether a forward step would sweep the body into a kept point: within its radius to the
  /// side and at most radius + step ahead.
  bool blocksStep(const ActionSpace& actions) const;
  /// Kept points on the body's left (x < 0) or right within `range` metres.
  int countSide(bool left, double range) const;
  std::size_t size() const { return points_.size(); }
  /// Agent frame: x right, forward is −z.
  const std::vector<Vec2>& points() const { return points_; }

 private:
  std::vector<Vec2> points_;
};

}  // namespace toponav::control
