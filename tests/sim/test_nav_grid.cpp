#include <gtest/gtest.h>

#include <cmath>

#include "core/common/json_util.h"
#include "core/common/rng.h"
#include "core/sim/collision_world.h"
#include "core/sim/nav_grid.h"

using namespace toponav;
using namespace toponav::sim;
using assets::Footprint;

namespace {

constexpr double kR = 0.1;  // agent radius
const double kInf = std::numeric_limits<double>::infinity();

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

assets::SceneObject object(int id, std::vector<Footprint> fps) {
  assets::SceneObject o;
  o.id = id;
  o.collision = std::move(fps);
  return o;
}

assets::Room room(const char* name, double x0, double x1, double z0, double z1) {
  assets::Room r;
  r.name = name;
  r.polygon = {{x0, z0}, {x1, z0}, {x1, z1}, {x0, z1}};
  return r;
}

// Two 4 x 4 m rooms whose outlines stop at the wall faces (as Sweet Home 3D draws them):
// A = [0, 4] x [0, 4], B = [4.1, 8.1] x [0, 4]; a 0.1 m wall at x in [4.0, 4.1] with a 0.9 m
// door gap at z in [1.55, 2.45]; 0.1 m outer walls; a 0.5 m box rotated by 30 deg in room B.
const Footprint kBox = [] {
  Footprint f = rect(5.85, 6.35, 0.75, 1.25, 0.0, 0.75);
  f.angle = deg2rad(30.0);
  return f;
}();

assets::Scene twoRooms(bool doorClosed = false) {
  assets::Scene s;
  s.rooms = {room("A", 0.0, 4.0, 0.0, 4.0), room("B", 4.1, 8.1, 0.0, 4.0)};
  s.objects.push_back(object(1, {rect(4.0, 4.1, -0.1, 1.55), rect(4.0, 4.1, 2.45, 4.1)}));
  s.objects.push_back(object(2, {rect(-0.1, 0.0, -0.1, 4.1), rect(8.1, 8.2, -0.1, 4.1),
                                 rect(-0.1, 8.2, -0.1, 0.0), rect(-0.1, 8.2, 4.0, 4.1)}));
  s.objects.push_back(object(3, {kBox}));
  if (doorClosed) s.objects.push_back(object(4, {rect(4.0, 4.1, 1.55, 2.45, 0.0, 2.1)}));
  return s;
}

double distanceToBox(const Vec2& p, const Footprint& f) {
  const Vec2 local = Pose2(f.cx, f.cz, f.angle).inverseTransform(p);
  return std::hypot(std::max(std::abs(local.x) - f.halfWidth, 0.0),
                    std::max(std::abs(local.z) - f.halfDepth, 0.0));
}

double clearance(const assets::Scene& s, const Vec2& p) {
  double d = kInf;
  for (const auto& o : s.objects)
    for (const auto& f : o.collision) d = std::min(d, distanceToBox(p, f));
  return d;
}

// Length of the shortest path from p (below the wall end, in room A or B) over a corner circle
// of radius r at c up to the circle's top point: tangent segment plus arc.
double legOverCorner(const Vec2& p, const Vec2& c, double r) {
  const double dx = p.x - c.x, dz = p.z - c.z, d = std::hypot(dx, dz);
  const double toTop = std::acos(dz / d);  // angle between (p - c) and +z
  return std::sqrt(d * d - r * r) + r * (toTop - std::acos(r / d));
}

}  // namespace

TEST(NavGrid, DoorIsNavigableAndWallsAreInflatedByTheRadius) {
  const assets::Scene scene = twoRooms();
  const NavGrid g(scene);
  EXPECT_TRUE(g.navigable(Vec2{4.05, 2.0}));   // door middle (outside both outlines)
  EXPECT_TRUE(g.navigable(Vec2{3.8, 1.0}));    // 0.2 m from the wall
  EXPECT_FALSE(g.navigable(Vec2{3.95, 1.0}));  // 0.05 m from the wall
  EXPECT_FALSE(g.navigable(Vec2{4.05, 1.0}));  // inside the wall
  EXPECT_FALSE(g.navigable(Vec2{6.1, 1.0}));   // inside the box
  EXPECT_FALSE(g.navigable(Vec2{-0.5, 2.0}));  // outside the grid
  // Every cell, against the definition: indoors and farther than the radius from all boxes.
  int navigableCells = 0;
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      const GridCell c{i, j};
      const double d = clearance(scene, g.cellCentre(c));
      EXPECT_EQ(g.navigable(c), g.indoors(c) && d > kR) << i << "," << j;
      navigableCells += g.navigable(c);
    }
  EXPECT_GT(navigableCells, 0);
}

TEST(NavGrid, CellsOutsideAllRoomsAreNotNavigable) {
  NavGridConfig cfg;
  cfg.roomMargin = 0.0;
  const NavGrid strict(twoRooms(), cfg);
  EXPECT_FALSE(strict.indoors(strict.cellOf({4.05, 2.0})));
  EXPECT_FALSE(strict.navigable(Vec2{4.05, 2.0}));  // the door gap lies between the outlines
  EXPECT_FALSE(strict.reachable({2.0, 2.0}, {6.0, 3.0}));
  const NavGrid bridged(twoRooms());
  EXPECT_FALSE(bridged.indoors(bridged.cellOf({-0.3, 2.0})));  // beyond the margin
  EXPECT_TRUE(bridged.reachable({2.0, 2.0}, {6.0, 3.0}));
}

TEST(NavGrid, GeodesicThroughTheDoorMatchesTheHandComputedPath) {
  const NavGrid g(twoRooms());
  // Points whose tangents to the wall-end circles run at 45 degrees (the 8-connected metric is
  // exact along diagonals), snapped to cell centres; the expected path is computed for those.
  const double s = 1.0 / std::sqrt(2.0);
  const Vec2 c1{4.0, 1.55}, c2{4.1, 1.55};  // wall-end corners, inflated by kR
  const Vec2 a = g.cellCentre(g.cellOf({c1.x - kR * s - s, c1.z + kR * s - s}));
  const Vec2 b = g.cellCentre(g.cellOf({c2.x + kR * s + s, c2.z + kR * s - s}));
  const double expected = legOverCorner(a, c1, kR) + (c2.x - c1.x) +
                          legOverCorner({2 * 4.05 - b.x, b.z}, c1, kR);  // b mirrored
  const double geo = g.geodesicDistance(a, b);
  // The grid path cannot undercut the true one by more than about a cell at the corners, and
  // the legs' small deviation from 45 degrees costs the 8-connected metric a few per cent.
  EXPECT_GT(geo, expected - g.config().cellSize);
  EXPECT_NEAR(geo, expected, 0.025 * expected);
  EXPECT_GT(geo, std::hypot(b.x - a.x, b.z - a.z) + 0.3);
  EXPECT_DOUBLE_EQ(g.geodesicDistance(a, b), g.geodesicDistance(b, a));
  EXPECT_TRUE(g.reachable(a, b));
}

TEST(NavGrid, GeodesicInOpenSpaceIsTheStraightLine) {
  const NavGrid g(twoRooms());
  const Vec2 a = g.cellCentre(g.cellOf({1.0, 1.0}));
  const Vec2 b{a.x + 2.0, a.z};
  const Vec2 c{a.x + 1.5, a.z + 1.5};
  EXPECT_NEAR(g.geodesicDistance(a, b), 2.0, 1e-9);
  EXPECT_NEAR(g.geodesicDistance(a, c), 1.5 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(g.geodesicDistance(a, a), 0.0);
}

TEST(NavGrid, ClosedRoomIsUnreachable) {
  const NavGrid g(twoRooms(/*doorClosed=*/true));
  const Vec2 a{2.0, 2.0}, b{6.0, 3.0};
  EXPECT_FALSE(g.reachable(a, b));
  EXPECT_EQ(g.geodesicDistance(a, b), kInf);
  EXPECT_TRUE(std::isfinite(g.geodesicDistance(a, {1.0, 3.0})));
  const std::vector<float> field = g.distanceField(a);
  EXPECT_EQ(g.distanceAt(field, b), kInf);
  EXPECT_EQ(g.distanceAt(field, a), 0.0);
  ASSERT_EQ(g.componentCount(), 2);
  EXPECT_EQ(g.componentOf(a), 0);  // room A has no box, so it is the larger one
  EXPECT_EQ(g.componentOf(b), 1);
  EXPECT_EQ(g.componentOf({4.05, 1.0}), -1);
  const double freeA = 3.8 * 3.8;
  const double inflatedBox = 0.5 * 0.5 + 4 * 0.5 * kR + kPi * kR * kR;
  EXPECT_NEAR(g.componentArea(0), freeA, 0.01 * freeA);
  EXPECT_NEAR(g.componentArea(1), freeA - inflatedBox, 0.01 * freeA);
}

TEST(NavGrid, AddedObstaclesGiveTheGridOfTheSceneWithThem) {
  // A pillar in the door: the copy equals the grid of the closed-door scene cell for cell,
  // and the original keeps its door.
  const NavGrid open(twoRooms());
  const NavGrid closed(twoRooms(/*doorClosed=*/true));
  const NavGrid blocked = open.withObstacles({object(9, {rect(4.0, 4.1, 1.55, 2.45, 0.0, 2.1)})});
  ASSERT_EQ(blocked.width(), closed.width());
  ASSERT_EQ(blocked.height(), closed.height());
  for (int j = 0; j < closed.height(); ++j)
    for (int i = 0; i < closed.width(); ++i) {
      const Vec2 c = closed.cellCentre({i, j});
      ASSERT_EQ(blocked.navigable(GridCell{i, j}), closed.navigable(GridCell{i, j}))
          << i << "," << j;
      ASSERT_EQ(blocked.componentOf(c), closed.componentOf(c)) << i << "," << j;
    }
  EXPECT_EQ(blocked.componentCount(), 2);
  EXPECT_TRUE(open.reachable({2.0, 2.0}, {6.0, 3.0}));
  EXPECT_FALSE(blocked.reachable({2.0, 2.0}, {6.0, 3.0}));
  // A footprint above the agent changes nothing.
  const NavGrid high = open.withObstacles({object(9, {rect(1.0, 2.0, 1.0, 2.0, 1.6, 2.0)})});
  EXPECT_NEAR(high.navigableArea(), open.navigableArea(), 1e-9);
}

TEST(NavGrid, NavigableAreaMatchesTheHandComputedFreeArea) {
  const NavGrid g(twoRooms());
  // Each room loses a radius-wide band along its walls; the doorway strip x in [3.9, 4.2],
  // z in [1.55, 2.45] is free except near the two wall ends (a 0.1 x 0.1 square and two
  // quarter discs each); the box costs its Minkowski sum with the disc.
  const double rooms = 2 * 3.8 * 3.8;
  const double doorway = 0.3 * 0.9 - 2 * (0.1 * kR + 2 * kPi * kR * kR / 4);
  const double inflatedBox = 0.5 * 0.5 + 4 * 0.5 * kR + kPi * kR * kR;
  const double expected = rooms + doorway - inflatedBox;
  EXPECT_NEAR(g.navigableArea(), expected, 0.01 * expected);
  ASSERT_EQ(g.componentCount(), 1);
  EXPECT_DOUBLE_EQ(g.componentArea(0), g.navigableArea());
}

TEST(NavGrid, DistanceFieldAgreesWithPointQueries) {
  const NavGrid g(twoRooms());
  const Vec2 goal{6.5, 3.0};
  const std::vector<float> field = g.distanceField(goal);
  ASSERT_EQ(field.size(), static_cast<std::size_t>(g.width() * g.height()));
  EXPECT_EQ(g.distanceAt(field, goal), 0.0);
  for (const Vec2 p : {Vec2{1.0, 1.0}, Vec2{3.5, 0.5}, Vec2{5.0, 0.4}, Vec2{7.5, 3.5}})
    EXPECT_NEAR(g.distanceAt(field, p), g.geodesicDistance(p, goal), 1e-5);
  EXPECT_EQ(g.distanceAt(field, {4.05, 1.0}), kInf);                  // in the wall
  EXPECT_EQ(g.distanceAt(field, {-5.0, 1.0}), kInf);                  // off the grid
  EXPECT_EQ(g.distanceAt(g.distanceField({4.05, 1.0}), goal), kInf);  // goal in an obstacle
}

TEST(NavGrid, RegionFieldIsTheDistanceToTheNearestRegionCell) {
  const NavGrid g(twoRooms());
  const Vec2 target{6.1, 1.0};  // the box centre: not navigable itself
  const double radius = 1.0;
  const std::vector<float> region = g.distanceFieldToRegion(target, radius);
  const Vec2 p{1.0, 3.0};
  // The graph is undirected, so the field from p gives every region cell's distance to p.
  const std::vector<float> fromP = g.distanceField(p);
  double best = kInf;
  int regionCells = 0;
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      const Vec2 c = g.cellCentre({i, j});
      if (!g.navigable(GridCell{i, j}) || std::hypot(c.x - target.x, c.z - target.z) > radius)
        continue;
      ++regionCells;
      EXPECT_EQ(region[g.index({i, j})], 0.0f);
      best = std::min(best, double(fromP[g.index({i, j})]));
    }
  EXPECT_GT(regionCells, 100);
  EXPECT_NEAR(g.distanceAt(region, p), best, 1e-4);
}

TEST(NavGrid, SamplesAreNavigableUniformAndDeterministic) {
  const NavGrid g(twoRooms());
  RandomStream r1(5), r2(5), r3(6);
  int inA = 0, differs = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const Vec2 p = g.sampleNavigable(r1, 0);
    const Vec2 q = g.sampleNavigable(r2, 0);
    const Vec2 o = g.sampleNavigable(r3);
    ASSERT_TRUE(g.navigable(p));
    ASSERT_TRUE(g.navigable(o));
    EXPECT_EQ(g.componentOf(p), 0);
    EXPECT_EQ(p.x, q.x);
    EXPECT_EQ(p.z, q.z);
    differs += (p.x != o.x || p.z != o.z);
    inA += p.x < 4.0;
  }
  EXPECT_GT(differs, n * 9 / 10);
  // Room A holds its 3.8 x 3.8 m of the free area; binomial sd is ~1.1 %.
  const double shareA = 3.8 * 3.8 / g.navigableArea();
  EXPECT_NEAR(double(inA) / n, shareA, 0.05);
}

TEST(NavGrid, NavigableCellsAreFreeForTheCollisionWorld) {
  const assets::Scene scene = twoRooms();
  const NavGrid g(scene);
  const CollisionWorld w(scene);
  int checked = 0;
  for (int j = 0; j < g.height(); j += 2)
    for (int i = 0; i < g.width(); i += 2)
      if (g.navigable(GridCell{i, j})) {
        ASSERT_TRUE(w.isFree(g.cellCentre({i, j}), kR, 1.5)) << i << "," << j;
        ++checked;
      }
  EXPECT_GT(checked, 2000);
}

TEST(NavGrid, FootprintsAboveTheAgentDoNotBlock) {
  assets::Scene s;
  s.rooms = {room("R", 0.0, 3.0, 0.0, 3.0)};
  s.objects.push_back(object(1, {rect(0.5, 1.0, 0.5, 1.0, 1.6, 2.0)}));   // wall cabinet
  s.objects.push_back(object(2, {rect(2.0, 2.5, 2.0, 2.5, 0.0, 0.02)}));  // low sill
  const NavGrid g(s);
  EXPECT_TRUE(g.navigable(Vec2{0.75, 0.75}));
  EXPECT_FALSE(g.navigable(Vec2{2.25, 2.25}));
  AgentConfig tall;
  tall.height = 1.8;
  EXPECT_FALSE(NavGrid(s, {}, tall).navigable(Vec2{0.75, 0.75}));
}

TEST(NavGrid, FenceKeepsTheAgentInARoomWithoutWalls) {
  assets::Scene s;
  s.rooms = {room("terrace", 0.0, 3.0, 0.0, 2.0)};
  const NavGrid g(s);
  const assets::SceneObject fence = g.fenceObject(s.nextId());
  ASSERT_FALSE(fence.collision.empty());
  for (const auto& f : fence.collision)  // every fence cell is outdoors
    EXPECT_FALSE(g.indoors(g.cellOf({f.cx, f.cz})));
  CollisionWorld w(s);
  EXPECT_FALSE(w.move({1.5, 1.0}, {5.0, 1.0}, kR, 1.5).collided);  // nothing stops it yet
  ASSERT_TRUE(w.addObject(fence));
  RandomStream rng(4);
  for (int k = 0; k < 200; ++k) {
    const Vec2 from = g.sampleNavigable(rng);
    const double a = rng.uniform(-kPi, kPi);
    const MoveResult m =
        w.move(from, {from.x + 4 * std::cos(a), from.z + 4 * std::sin(a)}, kR, 1.5);
    EXPECT_TRUE(m.collided);
    // Stopped within the room outline plus its margin.
    EXPECT_TRUE(g.indoors(g.cellOf(m.position))) << m.position.x << "," << m.position.z;
  }
}

TEST(NavGrid, OccupancyImageShowsTheThreeClasses) {
  const NavGrid g(twoRooms());
  int w = 0, h = 0;
  const std::vector<std::uint8_t> img = g.occupancyImage(w, h);
  ASSERT_EQ(w, g.width());
  ASSERT_EQ(h, g.height());
  ASSERT_EQ(img.size(), static_cast<std::size_t>(w * h));
  EXPECT_EQ(img[g.index(g.cellOf({4.05, 2.0}))], 255);
  EXPECT_EQ(img[g.index(g.cellOf({3.95, 1.0}))], 110);
  EXPECT_EQ(img[0], 0);
}

TEST(NavGrid, SceneWithoutRoomsIsEmpty) {
  assets::Scene s;
  const NavGrid g(s);
  EXPECT_EQ(g.width(), 0);
  EXPECT_EQ(g.navigableArea(), 0.0);
  EXPECT_FALSE(g.navigable(Vec2{0.0, 0.0}));
  EXPECT_EQ(g.componentCount(), 0);
}

TEST(NavGridConfigs, JsonRoundTripAndBadValues) {
  NavGridConfig c;
  c.cellSize = 0.1;
  c.roomMargin = 0.05;
  NavGridConfig d;
  JsonReadContext ctx;
  fromJson(toJson(c), d, ctx);
  EXPECT_EQ(d.cellSize, c.cellSize);
  EXPECT_EQ(d.roomMargin, c.roomMargin);
  EXPECT_TRUE(ctx.warnings.empty());
  NavGridConfig zero;
  zero.cellSize = 0.0;
  EXPECT_THROW(NavGrid(twoRooms(), zero), LoadError);
}
