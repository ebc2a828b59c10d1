#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/map/map_builder.h"

using namespace toponav;
using namespace toponav::map;
using perception::ObjectObservation;

namespace {

constexpr double kCamH = 1.25;

/// Open floor kCamH below the camera, or a wall `wall` metres ahead filling the view.
Observation view(double wall = 0.0) {
  Observation o;
  o.intrinsics = Intrinsics::fromHfov(48, 48, deg2rad(90.0));
  const Intrinsics& k = o.intrinsics;
  o.depth.assign(48 * 48, 0.0f);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 48; ++u) {
      const double b = (v - k.cy) / k.fy;
      float& d = o.depth[v * 48 + u];
      if (wall > 0.0)
        d = static_cast<float>(wall);
      else if (b > 0.0)
        d = static_cast<float>(kCamH / b);
    }
  return o;
}

ObjectObservation seen(std::uint32_t id, double x, double y, double z, int boxSide = 10) {
  ObjectObservation o;
  o.id = id;
  o.pixels = boxSide * boxSide;
  o.box = {0, 0, boxSide, boxSide};
  o.patch.assign(4 * 4 * 3, static_cast<std::uint8_t>(id));
  o.point[0] = x;
  o.point[1] = y;
  o.point[2] = z;
  o.hasPoint = true;
  return o;
}

/// The map position of camera point (x right, y down, z forward) seen from a camera at (px, pz)
/// with yaw psi, from the convention: forward = (-sin psi, -cos psi), right = (cos psi, -sin psi).
Vec3 expected(double px, double pz, double psi, double x, double y, double z) {
  const double s = std::sin(psi), c = std::cos(psi);
  return {px + x * c - z * s, kCamH - y, pz - x * s - z * c};
}

void expectNear(const Vec3& a, const Vec3& b) {
  EXPECT_NEAR(a.x, b.x, 1e-9);
  EXPECT_NEAR(a.y, b.y, 1e-9);
  EXPECT_NEAR(a.z, b.z, 1e-9);
}

const Observation kOpen = view();

}  // namespace

TEST(MapBuilder, ToMapFrameFollowsTheAxisConventions) {
  const double p[3] = {1.0, 0.25, 2.0};  // 1 m right, 0.25 m below the camera, 2 m ahead
  expectNear(MapBuilder::toMapFrame(Pose2(), kCamH, p), {1.0, 1.0, -2.0});
  // Facing -x (turned left by 90°): ahead is -x, right is -z.
  expectNear(MapBuilder::toMapFrame(Pose2(0, 0, kPi / 2), kCamH, p), {-2.0, 1.0, -1.0});
}

TEST(MapBuilder, OpenGateWritesObjectsAtTheEstimate) {
  MapBuilder b;
  const Pose2 est(1.0, 2.0, deg2rad(30.0));
  const auto near = seen(5, 0.5, 0.25, 2.0, 12);
  auto far = seen(6, 0.0, 0.0, 6.0);      // beyond maxObjectDepth (5 m)
  auto noPoint = seen(8, 0.0, 0.0, 1.0);  // no valid depth
  noPoint.hasPoint = false;
  const MapUpdate u = b.update(0, Action::Found, est, true, kOpen, {near, far, noPoint});
  EXPECT_EQ(u.node, 0);
  EXPECT_TRUE(u.newNode);
  EXPECT_EQ(u.objectsWritten, 1);
  EXPECT_EQ(u.pending, 0);
  const ObjectNode* o = b.map().object(5);
  ASSERT_NE(o, nullptr);
  expectNear(o->position, expected(1.0, 2.0, deg2rad(30.0), 0.5, 0.25, 2.0));
  EXPECT_EQ(o->seenFrom, std::vector<int>{0});
  ASSERT_EQ(o->patches.size(), 1u);
  EXPECT_EQ(o->patches[0].size, 4);
  EXPECT_EQ(o->patches[0].sourceArea, 144);
  EXPECT_EQ(o->patches[0].rgb, near.patch);
  EXPECT_FALSE(b.map().knows(6));
  EXPECT_FALSE(b.map().knows(8));
}

TEST(MapBuilder, ClosedGateQueuesAndWritesAtTheReanchoredPose) {
  MapBuilder b;
  b.update(0, Action::Found, Pose2(), true, kOpen, {});
  // Seen while the estimate is untrusted (and wrong): queued, not written.
  MapUpdate u =
      b.update(1, Action::MoveForward, Pose2(5, 5, 1.0), false, kOpen, {seen(7, 0.3, 0.2, 1.5, 8)});
  EXPECT_EQ(u.objectsDeferred, 1);
  EXPECT_EQ(u.pending, 1);
  EXPECT_FALSE(b.map().knows(7));
  const int sightingNode = u.node;
  b.update(2, Action::MoveForward, Pose2(5.1, 4.8, 1.0), false, kOpen, {});
  b.update(3, Action::MoveForward, Pose2(5.2, 4.6, 1.0), false, kOpen, {});
  // Trusted again after a left turn: since the sighting the agent went 0.5 m forward, then
  // turned 10° left, so the sighting's camera had yaw psi - 10° and stood 0.5 m behind.
  const double psi = 0.4, x = 2.0, z = -1.0;
  u = b.update(4, Action::TurnLeft, Pose2(x, z, psi), true, kOpen, {});
  EXPECT_EQ(u.objectsWritten, 1);
  EXPECT_EQ(u.pending, 0);
  const double camYaw = psi - deg2rad(10.0);
  const double cx = x + 0.5 * std::sin(camYaw), cz = z + 0.5 * std::cos(camYaw);
  const ObjectNode* o = b.map().object(7);
  ASSERT_NE(o, nullptr);
  expectNear(o->position, expected(cx, cz, camYaw, 0.3, 0.2, 1.5));
  EXPECT_EQ(o->seenFrom, std::vector<int>{sightingNode});
  EXPECT_EQ(o->firstStep, 1);
  ASSERT_EQ(o->patches.size(), 1u);
  EXPECT_EQ(o->patches[0].sourceArea, 64);
}

TEST(MapBuilder, KnownObjectsKeepTheirFirstPosition) {
  MapBuilder b;
  b.update(0, Action::Found, Pose2(), true, kOpen, {seen(3, 0, 0, 2.0, 10)});
  const Vec3 first = b.map().object(3)->position;
  expectNear(first, {0.0, kCamH, -2.0});
  // Seen again, elsewhere, with the gate open and closed: only patches and sightings grow.
  b.update(1, Action::MoveForward, Pose2(0, -0.25, 0), true, kOpen, {seen(3, 0.4, 0, 1.0, 20)});
  MapUpdate u =
      b.update(2, Action::MoveForward, Pose2(0, -0.5, 0), false, kOpen, {seen(3, -1, 0, 1, 30)});
  EXPECT_EQ(u.objectsDeferred, 0);  // known: nothing to queue
  EXPECT_EQ(u.pending, 0);
  const ObjectNode* o = b.map().object(3);
  EXPECT_EQ(o->position.x, first.x);
  EXPECT_EQ(o->position.y, first.y);
  EXPECT_EQ(o->position.z, first.z);
  EXPECT_EQ(o->seenFrom, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(o->patches.size(), 3u);
  EXPECT_EQ(b.map().objects().size(), 1u);
}

TEST(MapBuilder, QueueKeepsTheLatestSightingPerIdAndDropsTheOldest) {
  MapBuilderConfig cfg;
  cfg.pendingCapacity = 2;
  MapBuilder b(cfg);
  b.update(0, Action::Found, Pose2(), false, kOpen, {seen(1, 0, 0, 1.0, 30)});
  MapUpdate u = b.update(1, Action::Found, Pose2(), false, kOpen, {seen(1, 0.5, 0.1, 2.0, 10)});
  EXPECT_EQ(u.pending, 1);  // the same id replaces its entry
  // Released with no motion in between: at the trusted estimate, from the latest point.
  const Pose2 est(0.5, -1.0, deg2rad(-45.0));
  u = b.update(2, Action::Found, est, true, kOpen, {});
  EXPECT_EQ(u.objectsWritten, 1);
  const ObjectNode* o = b.map().object(1);
  ASSERT_NE(o, nullptr);
  expectNear(o->position, expected(0.5, -1.0, deg2rad(-45.0), 0.5, 0.1, 2.0));
  ASSERT_EQ(o->patches.size(), 1u);
  EXPECT_EQ(o->patches[0].sourceArea, 900);  // the bigger patch of the two was kept

  b.reset();
  EXPECT_EQ(b.map().nodeCount(), 0);
  b.update(0, Action::Found, Pose2(), false, kOpen, {seen(1, 0, 0, 1)});
  b.update(1, Action::Found, Pose2(), false, kOpen, {seen(2, 0, 0, 1)});
  u = b.update(2, Action::Found, Pose2(), false, kOpen, {seen(3, 0, 0, 1)});
  EXPECT_EQ(u.pending, 2);
  EXPECT_EQ(b.pending(), 2);
  u = b.update(3, Action::Found, Pose2(), true, kOpen, {});
  EXPECT_EQ(u.objectsWritten, 2);
  EXPECT_FALSE(b.map().knows(1));  // the oldest was dropped
  EXPECT_TRUE(b.map().knows(2));
  EXPECT_TRUE(b.map().knows(3));
}

TEST(MapBuilder, ThisStepsSightingBeatsAQueuedOne) {
  MapBuilder b;
  b.update(0, Action::Found, Pose2(), false, kOpen, {seen(4, 1.0, 0, 1.0, 10)});
  b.update(1, Action::MoveForward, Pose2(0, -0.25, 0), true, kOpen, {seen(4, 0.0, 0, 3.0, 20)});
  const ObjectNode* o = b.map().object(4);
  ASSERT_NE(o, nullptr);
  expectNear(o->position, expected(0, -0.25, 0, 0.0, 0, 3.0));
  EXPECT_EQ(o->patches.size(), 2u);  // the queued patch still joins
  EXPECT_EQ(o->seenFrom, (std::vector<int>{0, 1}));
}

TEST(MapBuilder, SeenEdgesComeFromTheDepthImage) {
  // Nodes A (0, -0.6) and B (0.7, -0.6), then the agent stands at C (0, 0) facing -z: A is 0.6 m
  // ahead but 1.62 m away by the walked route C-B-A, so only the view can link C and A.
  auto run = [](bool seenEdges, const Observation& atC) {
    MapBuilderConfig cfg;
    cfg.seenEdges = seenEdges;
    MapBuilder b(cfg);
    b.update(0, Action::Found, Pose2(0, -0.6, 0), true, kOpen, {});
    b.update(1, Action::Found, Pose2(0.7, -0.6, kPi / 2), true, kOpen, {});
    const MapUpdate u = b.update(2, Action::Found, Pose2(0, 0, 0), true, atC, {});
    EXPECT_EQ(u.node, 2);
    for (const Edge& e : b.map().node(2).edges)
      if (e.to == 0) return static_cast<int>(e.kind);
    return -1;
  };
  EXPECT_EQ(run(true, kOpen), static_cast<int>(EdgeKind::Seen));
  EXPECT_EQ(run(true, view(0.4)), -1);  // a wall in between
  EXPECT_EQ(run(false, kOpen), -1);
}

TEST(MapBuilder, ConfigRoundTripsThroughJson) {
  MapBuilderConfig c;
  c.map.linkRadius = 1.2;
  c.map.maxPatches = 3;
  c.freeSpace.margin = 0.2;
  c.maxObjectDepth = 4.0;
  c.pendingCapacity = 12;
  c.seenEdges = false;
  const Json j = toJson(c);
  MapBuilderConfig back;
  JsonReadContext ctx;
  fromJson(j, back, ctx);
  EXPECT_TRUE(ctx.warnings.empty());
  EXPECT_EQ(back.map.linkRadius, 1.2);
  EXPECT_EQ(back.map.maxPatches, 3);
  EXPECT_EQ(back.freeSpace.margin, 0.2);
  EXPECT_EQ(back.maxObjectDepth, 4.0);
  EXPECT_EQ(back.pendingCapacity, 12);
  EXPECT_FALSE(back.seenEdges);
  EXPECT_EQ(toJson(back), j);
  Json bad = j;
  bad["map"]["linkRadius"] = "far";
  try {
    fromJson(bad, back, ctx);
    ADD_FAILURE() << "a string for a number was accepted";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.where(), "map.linkRadius");
  }
}

TEST(MapBuilder, WithMaxDriftAWideSpreadDrawsNoFloorAndAnExactPoseDrawsItAll) {
  MapBuilderConfig c;
  c.explored.maxDrift = 0.25;
  using Cell = ExploredGrid::Cell;
  MapBuilder wide(c);
  wide.update(0, Action::Found, Pose2(), true, kOpen, {}, {0.3, 0.0});  // 0.3 m > 0.25 m
  EXPECT_EQ(wide.explored().count(Cell::Free), 0);
  MapBuilder exact(c);
  exact.update(0, Action::Found, Pose2(), true, kOpen, {});
  MapBuilder narrow(c);
  narrow.update(0, Action::Found, Pose2(), true, kOpen, {}, {0.05, 0.2});  // rays cut at 1 m
  EXPECT_GT(exact.explored().count(Cell::Free), narrow.explored().count(Cell::Free));
  EXPECT_GT(narrow.explored().count(Cell::Free), 0);
  const auto far = exact.explored().indexOf({0.0, -3.0});
  EXPECT_EQ(exact.explored().at(far), Cell::Free);
  EXPECT_EQ(narrow.explored().at(far), Cell::Unknown);
}

TEST(MapBuilder, WithClosedGateSdTheFloorIsDrawnUnderAClosedGateWhileThePoseIsTightEnough) {
  using Cell = ExploredGrid::Cell;
  const ObjectObservation chair = seen(7, 0.0, 0.5, 2.0);
  MapBuilder off;  // the default: a closed gate draws nothing
  off.update(0, Action::Found, Pose2(), false, kOpen, {chair}, {0.3, 0.0});
  EXPECT_EQ(off.explored().count(Cell::Free), 0);
  MapBuilderConfig c;
  c.explored.closedGateSd = 0.5;
  MapBuilder tight(c);
  const MapUpdate u = tight.update(0, Action::Found, Pose2(), false, kOpen, {chair}, {0.3, 0.0});
  EXPECT_GT(tight.explored().count(Cell::Free), 0);
  EXPECT_EQ(u.objectsWritten, 0);  // objects still wait for the gate
  EXPECT_FALSE(tight.map().knows(7));
  MapBuilder loose(c);
  loose.update(0, Action::Found, Pose2(), false, kOpen, {chair}, {0.6, 0.0});
  EXPECT_EQ(loose.explored().count(Cell::Free), 0);
}
