#include "core/map/map_builder.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/common/check.h"

namespace toponav::map {

namespace {

/// Whether a sighting is near enough to give the object a position.
bool positioned(const perception::ObjectObservation& o, double maxDepth) {
  return o.hasPoint && o.point[2] > 0.0 && o.point[2] <= maxDepth;
}

}  // namespace

MapBuilder::MapBuilder(const MapBuilderConfig& config, const ActionSpace& actions)
    : config_(config), actions_(actions), map_(config.map), explored_(config.explored) {}

void MapBuilder::setConfig(const MapBuilderConfig& c) {
  config_ = c;
  map_.setConfig(c.map);
  explored_.setConfig(c.explored);
  const std::size_t cap = static_cast<std::size_t>(std::max(c.pendingCapacity, 0));
  if (pending_.size() > cap) pending_.erase(pending_.begin(), pending_.end() - cap);
}

void MapBuilder::reset() {
  map_.clear();
  explored_.clear();
  pending_.clear();
}

Vec3 MapBuilder::toMapFrame(const Pose2& pose, double cameraHeight, const double camPoint[3]) {
  // Camera x right, z forward; Pose2's local frame is x right, z backward.
  const Vec2 g = pose.transform({camPoint[0], -camPoint[2]});
  return {g.x, cameraHeight - camPoint[1], g.z};
}

void MapBuilder::carryPending(Action commanded) {
  if (commanded == Action::Found) return;
  const Pose2 motion = actions_.motion(commanded);  // the new frame in the old, as commanded
  const Pose2 inv = motion.inverse();
  for (Pending& p : pending_) p.cameraInAgent = inv * p.cameraInAgent;
}

int MapBuilder::releasePending(const Pose2& estimate) {
  int written = 0;
  for (Pending& p : pending_) {
    if (map_.knows(p.id)) {
      map_.updateKnownObject(p.id, std::move(p.patch), p.node);
    } else {
      const Vec3 pos = toMapFrame(estimate * p.cameraInAgent, actions_.cameraHeight, p.camPoint);
      written += map_.writeObject(p.id, pos, std::move(p.patch), p.node, p.step) ? 1 : 0;
    }
  }
  pending_.clear();
  return written;
}

MapUpdate MapBuilder::update(int step, Action commanded, const Pose2& estimate, bool trustworthy,
                             const Observation& obs,
                             const std::vector<perception::ObjectObservation>& objects,
                             const PoseSpread& spread) {
  MapUpdate out;
  if (map_.currentNode() >= 0) carryPending(commanded);  // the first update moves nothing

  const int before = map_.nodeCount();
  if (config_.seenEdges) {
    const DepthFreeSpace view(obs, estimate, config_.freeSpace, actions_);
    out.node = map_.addPose(estimate, step, &view);
  } else {
    out.node = map_.addPose(estimate, step, nullptr);
  }
  out.newNode = map_.nodeCount() > before;

  const double closedSd = explored_.config().closedGateSd;
  if (trustworthy || (closedSd > 0.0 && spread.positionSd <= closedSd)) {
    const double range = explored_.driftRange(spread.positionSd, spread.yawSd);
    if (range > 0.0) {
      explored_.integrate(obs, estimate, actions_.cameraHeight, range);
      if (commanded == Action::MoveForward && obs.collided) explored_.markBump(estimate);
    }
  }
  if (trustworthy) {
    // This step's sightings first: seen from a trusted pose they beat a carried one; a queued
    // sighting of the same id then only adds its patch and node.
    for (const auto& o : objects) {
      if (positioned(o, config_.maxObjectDepth)) {
        const Vec3 pos = toMapFrame(estimate, actions_.cameraHeight, o.point);
        out.objectsWritten += map_.writeObject(o.id, pos, patchOf(o, step), out.node, step) ? 1 : 0;
      } else if (map_.knows(o.id)) {
        map_.updateKnownObject(o.id, patchOf(o, step), out.node);
      }
    }
    out.objectsWritten += releasePending(estimate);
  } else {
    const std::size_t cap = static_cast<std::size_t>(std::max(config_.pendingCapacity, 0));
    for (const auto& o : objects) {
      if (map_.knows(o.id)) {
        map_.updateKnownObject(o.id, patchOf(o, step), out.node);
        continue;
      }
      if (!positioned(o, config_.maxObjectDepth) || cap == 0) continue;
      Pending p;
      p.id = o.id;
      std::copy(o.point, o.point + 3, p.camPoint);
      p.node = out.node;
      p.patch = patchOf(o, step);
      p.step = step;
      // One entry per id, the latest: its carried motion is the shortest. The bigger patch of
      // the two is kept, since a patch does not depend on the pose.
      const auto old = std::find_if(pending_.begin(), pending_.end(),
                                    [&](const Pending& q) { return q.id == o.id; });
      if (old != pending_.end()) {
        if (old->patch.sourceArea > p.patch.sourceArea) p.patch = std::move(old->patch);
        pending_.erase(old);
      }
      if (pending_.size() >= cap) pending_.erase(pending_.begin());  // the oldest goes
      pending_.push_back(std::move(p));
      ++out.objectsDeferred;
    }
  }
  out.pending = pending();
  return out;
}

Patch patchOf(const perception::ObjectObservation& o, int step) {
  Patch p;
  p.size = static_cast<int>(std::lround(std::sqrt(o.patch.size() / 3.0)));
  TOPONAV_ASSERT_MSG(static_cast<std::size_t>(p.size) * p.size * 3 == o.patch.size(),
                     "patch of " << o.patch.size() << " bytes is not a square RGB image");
  p.rgb = o.patch;
  p.sourceArea = o.box.area();
  p.step = step;
  return p;
}

}  // namespace toponav::map
