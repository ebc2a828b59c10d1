#include <gtest/gtest.h>

#include <cmath>

#include "core/common/rng.h"
#include "core/sim/agent.h"
#include "core/sim/collision_world.h"

using namespace toponav;
using namespace toponav::sim;
using assets::Footprint;

namespace {

constexpr double kR = 0.1;  // agent radius
constexpr double kH = 1.5;  // agent height

Footprint rect(double x0, double x1, double z0, double z1, double y0 = 0.0, double y1 = 2.5) {
  Footprint f;
  f.cx = 0.5 * (x0 + x1);
  f.cz = 0.5 * (z0 + z1);
  f.halfWidth = 0.5 * (x1 - x0);
  f.halfDepth = 0.5 * (z1 - z0);
  f.yMin = y0;
  f.yMax = y1;
  return f;
}

assets::SceneObject object(int id, std::vector<Footprint> fps,
                           assets::ObjectKind kind = assets::ObjectKind::Wall) {
  assets::SceneObject o;
  o.id = id;
  o.kind = kind;
  o.name = "obj" + std::to_string(id);
  o.collision = std::move(fps);
  return o;
}

// Two 4 x 4 m rooms: A = [0, 4] x [0, 4], B = [4.1, 8.1] x [0, 4], separated by a 0.1 m wall
// at x in [4.0, 4.1] with a 0.9 m door gap at z in [1.55, 2.45]; outer walls 0.1 m thick;
// a 0.5 m box rotated by 30 degrees at (6.1, 1.0) in room B.
assets::Scene twoRooms() {
  assets::Scene s;
  s.name = "two rooms";
  s.objects.push_back(object(1, {rect(4.0, 4.1, -0.1, 1.55), rect(4.0, 4.1, 2.45, 4.1)}));
  s.objects.push_back(object(2, {rect(-0.1, 0.0, -0.1, 4.1), rect(8.1, 8.2, -0.1, 4.1),
                                 rect(-0.1, 8.2, -0.1, 0.0), rect(-0.1, 8.2, 4.0, 4.1)}));
  Footprint box = rect(5.85, 6.35, 0.75, 1.25, 0.0, 0.75);
  box.angle = deg2rad(30.0);
  s.objects.push_back(object(3, {box}, assets::ObjectKind::Furniture));
  return s;
}

// Exact 2D distance from p to an oriented footprint (0 inside).
double distanceToBox(const Vec2& p, const Footprint& f) {
  const Vec2 local = Pose2(f.cx, f.cz, f.angle).inverseTransform(p);
  const double qx = std::max(std::abs(local.x) - f.halfWidth, 0.0);
  const double qz = std::max(std::abs(local.z) - f.halfDepth, 0.0);
  return std::hypot(qx, qz);
}

double clearance(const assets::Scene& s, const Vec2& p) {
  double d = 1e9;
  for (const auto& o : s.objects)
    for (const auto& f : o.collision)
      if (f.yMin < kH && f.yMax > 0.0) d = std::min(d, distanceToBox(p, f));
  return d;
}

// Yaw whose forward direction is (dx, dz): forward = (-sin yaw, -cos yaw).
double yawFacing(double dx, double dz) { return std::atan2(-dx, -dz); }

}  // namespace

TEST(CollisionWorld, BuildsOneBoxPerFootprint) {
  const CollisionWorld w(twoRooms());
  EXPECT_EQ(w.boxCount(), 7);
  EXPECT_TRUE(w.hasObject(1));
  EXPECT_TRUE(w.hasObject(3));
  EXPECT_FALSE(w.hasObject(4));
}

TEST(CollisionWorld, FreeMoveReachesTheDesiredPoint) {
  const CollisionWorld w(twoRooms());
  const MoveResult m = w.move({1.0, 1.0}, {1.2, 1.15}, kR, kH);
  EXPECT_FALSE(m.collided);
  EXPECT_DOUBLE_EQ(m.position.x, 1.2);
  EXPECT_DOUBLE_EQ(m.position.z, 1.15);
  EXPECT_EQ(m.hitObjectId, 0);
}

TEST(CollisionWorld, WallStopsStraightDrivesOutsideTheDoor) {
  const assets::Scene scene = twoRooms();
  const CollisionWorld w(scene);
  const Agent proto(AgentConfig{}, ActuationConfig{}.noiseless());
  RandomStream rng(1);
  const double yaw = yawFacing(1.0, 0.0);  // +x, straight at the middle wall
  for (double z : {0.2, 0.5, 0.8, 1.1, 1.3, 2.7, 3.0, 3.3, 3.6, 3.8}) {
    for (double x : {2.93, 3.47, 3.81}) {  // not on the step grid: no exact touching
      Agent a = proto;
      a.setPose(Pose2(x, z, yaw));
      bool collided = false;
      for (int k = 0; k < 8; ++k)
        collided = a.step(Action::MoveForward, rng, w).collided || collided;
      SCOPED_TRACE("start x=" + std::to_string(x) + " z=" + std::to_string(z));
      EXPECT_TRUE(collided);
      EXPECT_EQ(w.move(a.pose().position(), {5.0, z}, kR, kH).hitObjectId, 1);
      // Ends at the wall, on room A's side, at least a radius away from its face.
      EXPECT_LE(a.pose().x(), 4.0 - kR + 1e-9);
      EXPECT_GT(a.pose().x(), 4.0 - kR - 0.01);
      EXPECT_NEAR(a.pose().z(), z, 1e-9);  // perpendicular hit: nothing to slide along
    }
  }
}

TEST(CollisionWorld, NoisyDrivesAtTheWallNeverCrossIt) {
  const assets::Scene scene = twoRooms();
  const CollisionWorld w(scene);
  RandomStream rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const double z = trial % 2 ? rng.uniform(0.3, 1.0) : rng.uniform(3.0, 3.7);
    Agent a(AgentConfig{}, ActuationConfig{}, Pose2(rng.uniform(2.5, 3.8), z, yawFacing(1, 0)));
    bool collided = false;
    for (int k = 0; k < 12; ++k) {
      const StepResult r = a.step(Action::MoveForward, rng, w);
      collided = collided || r.collided;
      ASSERT_LT(a.pose().x(), 4.0 - kR + 1e-6) << "trial " << trial << " step " << k;
    }
    EXPECT_TRUE(collided) << "trial " << trial;
  }
}

TEST(CollisionWorld, PassesThroughTheMiddleOfTheDoor) {
  const CollisionWorld w(twoRooms());
  Agent a(AgentConfig{}, ActuationConfig{}.noiseless(), Pose2(3.5, 2.0, yawFacing(1, 0)));
  RandomStream rng(3);
  for (int k = 0; k < 6; ++k) EXPECT_FALSE(a.step(Action::MoveForward, rng, w).collided);
  EXPECT_NEAR(a.pose().x(), 5.0, 1e-9);
  EXPECT_NEAR(a.pose().z(), 2.0, 1e-9);
}

TEST(CollisionWorld, SlidesAlongAWallHitAt45Degrees) {
  const CollisionWorld w(twoRooms());
  // 0.1 m of free space between the cylinder and the wall face x = 4.0, heading (+x, -z).
  const Vec2 from{3.8, 1.0};
  const double step = 0.25;
  const Vec2 desired{from.x + step * std::cos(kPi / 4), from.z - step * std::sin(kPi / 4)};
  const MoveResult m = w.move(from, desired, kR, kH);
  EXPECT_TRUE(m.collided);
  EXPECT_EQ(m.hitObjectId, 1);
  // Stopped at the face (distance >= radius), within a few contact margins of it.
  EXPECT_LE(m.position.x, 4.0 - kR);
  EXPECT_GT(m.position.x, 4.0 - kR - 5 * CollisionWorld::kContactMargin);
  // Moved along the wall by the tangential part of the whole step: the part before the contact
  // plus the slide (the stand-off before the contact is made up by a longer slide).
  const double along = from.z - m.position.z;
  EXPECT_NEAR(along, step * std::cos(kPi / 4), 2 * CollisionWorld::kContactMargin);
  EXPECT_NEAR(m.normal.x, -1.0, 1e-3);
  EXPECT_NEAR(m.normal.z, 0.0, 1e-3);
}

TEST(CollisionWorld, CornerStopsOnBothWalls) {
  const assets::Scene scene = twoRooms();
  const CollisionWorld w(scene);
  const MoveResult m = w.move({0.3, 0.3}, {-0.5, -0.4}, kR, kH);
  EXPECT_TRUE(m.collided);
  EXPECT_GE(m.position.x, kR);
  EXPECT_GE(m.position.z, kR);
  EXPECT_LT(m.position.x, kR + 0.01);
  EXPECT_LT(m.position.z, kR + 0.01);
}

TEST(CollisionWorld, RotatedBoxStopsTheAgentOutsideIt) {
  const assets::Scene scene = twoRooms();
  const CollisionWorld w(scene);
  const Vec2 centre{6.1, 1.0};
  for (int k = 0; k < 24; ++k) {
    const double a = deg2rad(15.0 * k);
    const Vec2 from{centre.x + 0.8 * std::cos(a), centre.z + 0.8 * std::sin(a)};
    if (from.z < kR + 0.05) continue;  // against the outer wall
    const MoveResult m = w.move(from, centre, kR, kH);
    EXPECT_TRUE(m.collided) << k;
    EXPECT_GE(clearance(scene, m.position), kR - 1e-4) << k;
    EXPECT_LT(clearance(scene, m.position), kR + 0.02) << k;
  }
}

TEST(CollisionWorld, RandomNoisyWalkNeverEndsInsideAnObstacle) {
  const assets::Scene scene = twoRooms();
  const CollisionWorld w(scene);
  Agent a(AgentConfig{}, ActuationConfig{}, Pose2(2.0, 2.0, 0.3));
  RandomStream noise(11), choose(12);
  int collisions = 0;
  for (int k = 0; k < 4000; ++k) {
    const double u = choose.uniform();
    const Action act =
        u < 0.7 ? Action::MoveForward : (u < 0.85 ? Action::TurnLeft : Action::TurnRight);
    const StepResult r = a.step(act, noise, w);
    collisions += r.collided;
    const Vec2 p = a.pose().position();
    ASSERT_GE(clearance(scene, p), kR - 1e-4) << "step " << k;
    ASSERT_TRUE(w.isFree(p, kR, kH)) << "step " << k;
    ASSERT_TRUE(p.x > 0.0 && p.x < 8.1 && p.z > 0.0 && p.z < 4.0) << "escaped at step " << k;
  }
  EXPECT_GT(collisions, 50);  // the walk did press against things
}

TEST(CollisionWorld, DenseClutterNeverPenetrates) {
  // 150 random rotated boxes, 5000 random 0.25 m moves from free starts.
  RandomStream rng(3);
  assets::Scene scene;
  for (int k = 0; k < 150; ++k) {
    Footprint f = rect(0, 0, 0, 0, 0.0, 1.0);
    f.cx = rng.uniform(0, 8);
    f.cz = rng.uniform(0, 6);
    f.halfWidth = rng.uniform(0.01, 0.4);
    f.halfDepth = rng.uniform(0.01, 0.4);
    f.angle = rng.uniform(-kPi, kPi);
    scene.objects.push_back(object(k + 1, {f}, assets::ObjectKind::Furniture));
  }
  const CollisionWorld w(scene);
  int moves = 0, collided = 0;
  while (moves < 5000) {
    const Vec2 p{rng.uniform(0, 8), rng.uniform(0, 6)};
    if (clearance(scene, p) <= kR) continue;
    const double a = rng.uniform(-kPi, kPi);
    const Vec2 q{p.x + 0.25 * std::cos(a), p.z + 0.25 * std::sin(a)};
    const MoveResult m = w.move(p, q, kR, kH);
    ++moves;
    collided += m.collided;
    ASSERT_GE(clearance(scene, m.position), kR - 1e-4) << "move " << moves;
    if (!m.collided) {
      EXPECT_EQ(m.position.x, q.x);
      EXPECT_EQ(m.position.z, q.z);
    }
  }
  EXPECT_GT(collided, 500);
}

TEST(CollisionWorld, StopsAtASlabThatBulletsOwnSweepMissed) {
  // Bullet 3.24's convexSweepTest (conservative advancement, sphere vs box) returned "no hit"
  // for this sweep although its end overlaps the slab by 2 cm; the move must stop at the slab.
  assets::Scene scene;
  Footprint slab;
  slab.cx = 8.9022917292027959;
  slab.cz = 6.2328628311132883;
  slab.halfWidth = 0.032197602178356877;
  slab.halfDepth = 0.22575519598751345;
  slab.angle = -1.5770070095075459;
  slab.yMax = 1.0;
  scene.objects.push_back(object(1, {slab}, assets::ObjectKind::Furniture));
  const CollisionWorld w(scene);
  const Vec2 from{8.9492651648513402, 5.8874353808695492};
  const Vec2 to{8.8576948003594396, 6.1200614076739903};
  ASSERT_LT(clearance(scene, to), kR - 0.01);  // the straight move would end inside
  const MoveResult m = w.move(from, to, kR, kH);
  EXPECT_TRUE(m.collided);
  EXPECT_EQ(m.hitObjectId, 1);
  EXPECT_GE(clearance(scene, m.position), kR - 1e-4);
  EXPECT_LT(clearance(scene, m.position), kR + 0.005);
}

TEST(CollisionWorld, IsFreeFollowsTheBoxGeometry) {
  const CollisionWorld w(twoRooms());
  EXPECT_TRUE(w.isFree({2.0, 2.0}, kR, kH));
  EXPECT_TRUE(w.isFree({4.0 - kR - 0.0005, 1.0}, kR, kH));  // just short of the face
  EXPECT_FALSE(w.isFree({4.0 - kR + 0.005, 1.0}, kR, kH));  // 5 mm into it
  EXPECT_FALSE(w.isFree({4.05, 1.0}, kR, kH));              // inside the wall
  EXPECT_TRUE(w.isFree({4.05, 2.0}, kR, kH));               // in the door gap
  EXPECT_FALSE(w.isFree({6.1, 1.0}, kR, kH));               // inside the box
  // The rotated box: along its local x axis, its face is 0.25 m from the centre.
  const Pose2 boxPose(6.1, 1.0, deg2rad(30.0));
  EXPECT_TRUE(w.isFree(boxPose.transform({0.25 + kR + 0.002, 0.0}), kR, kH));
  EXPECT_FALSE(w.isFree(boxPose.transform({0.25 + kR - 0.005, 0.0}), kR, kH));
}

TEST(CollisionWorld, VerticalExtentDecidesWhatBlocks) {
  assets::Scene s;
  s.objects.push_back(object(1, {rect(1.0, 1.5, -0.5, 0.5, 1.5, 2.0)}));   // at agent height
  s.objects.push_back(object(2, {rect(3.0, 3.5, -0.5, 0.5, 1.4, 2.0)}));   // reaches down
  s.objects.push_back(object(3, {rect(5.0, 5.5, -0.5, 0.5, 0.0, 0.03)}));  // low sill
  s.objects.push_back(object(4, {rect(7.0, 7.5, -0.5, 0.5, -0.2, 0.0)}));  // below the floor
  const CollisionWorld w(s);
  EXPECT_TRUE(w.isFree({1.25, 0.0}, kR, kH));
  EXPECT_FALSE(w.isFree({3.25, 0.0}, kR, kH));
  EXPECT_FALSE(w.isFree({5.25, 0.0}, kR, kH));
  EXPECT_TRUE(w.isFree({7.25, 0.0}, kR, kH));
  // A shorter agent passes under the box that stops a tall one.
  EXPECT_TRUE(w.isFree({3.25, 0.0}, kR, 1.2));
  // Sweeping along +x: the overhang at 1.5 m is passed, the one at 1.4 m stops the agent.
  const MoveResult m = w.move({0.0, 0.0}, {2.5, 0.0}, kR, kH);
  EXPECT_FALSE(m.collided);
  const MoveResult n = w.move({2.5, 0.0}, {4.0, 0.0}, kR, kH);
  EXPECT_TRUE(n.collided);
  EXPECT_EQ(n.hitObjectId, 2);
  EXPECT_NEAR(n.position.x, 3.0 - kR, 0.005);
}

TEST(CollisionWorld, AddAndRemoveTargetObjects) {
  CollisionWorld w(twoRooms());
  const Vec2 from{1.0, 3.0}, to{2.0, 3.0};
  EXPECT_FALSE(w.move(from, to, kR, kH).collided);
  const assets::SceneObject target =
      object(10, {rect(1.5, 1.7, 2.9, 3.1, 0.0, 0.8)}, assets::ObjectKind::Furniture);
  ASSERT_TRUE(w.addObject(target));
  EXPECT_FALSE(w.addObject(target));  // duplicate id
  EXPECT_EQ(w.boxCount(), 8);
  const MoveResult blocked = w.move(from, to, kR, kH);
  EXPECT_TRUE(blocked.collided);
  EXPECT_EQ(blocked.hitObjectId, 10);
  EXPECT_LE(blocked.position.x, 1.5 - kR);
  EXPECT_FALSE(w.isFree({1.6, 3.0}, kR, kH));
  ASSERT_TRUE(w.removeObject(10));
  EXPECT_FALSE(w.removeObject(10));
  EXPECT_EQ(w.boxCount(), 7);
  EXPECT_FALSE(w.move(from, to, kR, kH).collided);
  EXPECT_TRUE(w.isFree({1.6, 3.0}, kR, kH));
  // Scene objects can be removed too (e.g. a door opened).
  ASSERT_TRUE(w.removeObject(1));
  EXPECT_FALSE(w.move({3.5, 1.0}, {4.6, 1.0}, kR, kH).collided);
}

TEST(CollisionWorld, MovedWorldStillWorks) {
  CollisionWorld a(twoRooms());
  CollisionWorld b(std::move(a));
  EXPECT_EQ(b.boxCount(), 7);
  EXPECT_FALSE(b.isFree({4.05, 1.0}, kR, kH));
}
