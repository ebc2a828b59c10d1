#pragma once
// The collision backend (DESIGN.md convention 3): wraps Bullet's btCollisionWorld so that the
// rest of the project never includes Bullet. Obstacles are the scene's collision footprints as
// static 3D boxes; the agent is a vertical cylinder standing on y = 0 that is swept across the
// ground plane and slides along what it hits (as Habitat-sim's allow_sliding does). Bullet's
// broadphase selects the candidate boxes; contacts are solved exactly (see the .cpp for why).
//
// Not safe for concurrent calls: Bullet's broadphase queries use internal scratch stacks.

#include <memory>

#include "core/assets/scene.h"
#include "core/common/pose2.h"

namespace toponav::sim {

struct MoveResult {
  Vec2 position;          ///< final position, metres
  bool collided = false;  ///< some contact happened on the way
  Vec2 normal;            ///< last contact normal on the ground plane (unit), zero if none
  int hitObjectId = 0;    ///< scene object id of the last contact, 0 if none
};

class CollisionWorld {
 public:
  /// Clearance kept to an obstacle after a contact, metres.
  static constexpr double kContactMargin = 0.001;
  /// At most this many sweeps per move (the first plus the slides).
  static constexpr int kMaxSweeps = 3;

  /// An empty world.
  CollisionWorld();
  /// Every SceneObject's collision footprints become static boxes tagged with the object id.
  explicit CollisionWorld(const assets::Scene& scene);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Adds an object's footprints (e.g. a target placed for an episode). Returns false (and
  /// logs) if an object with this id is already present.
  bool addObject(const assets::SceneObject& object);
  /// Removes all boxes of the object. Returns false (and logs) if the id is unknown.
  bool removeObject(int id);
  bool hasObject(int id) const;
  /// Number of boxes in the world.
  int boxCount() const;

  /// Sweeps a cylinder (radius, height in metres, base on y = 0) from `from` toward `desired`.
  /// On a hit it stops kContactMargin short of contact and slides: the remaining motion is
  /// projected onto the contact's tangent and swept again. The result never overlaps an
  /// obstacle if `from` did not.
  MoveResult move(const Vec2& from, const Vec2& desired, double radius, double height) const;
  /// True if the cylinder at `p` overlaps no obstacle (touching counts as free).
  bool isFree(const Vec2& p, double radius, double height) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace toponav::sim
