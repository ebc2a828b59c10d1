// The explored floor against depth images the test ray-casts itself (tests/map/box_depth.h):
// a camera at the map origin looking along -z, so a point `f` metres ahead and `r` to the
// right is the map point (r, -f).
#include <gtest/gtest.h>

#include <cmath>

#include "core/map/explored_grid.h"
#include "tests/map/box_depth.h"

using namespace toponav;
using namespace toponav::map;
using toponav::test::Box;
using toponav::test::kCamH;
using toponav::test::render;

namespace {

using Cell = ExploredGrid::Cell;
const Pose2 kCam(0.0, 0.0, 0.0);

// A corridor 1.2 m wide ending in a wall 3 m ahead; its left wall has a 1 m gap 1.5–2.5 m
// ahead, through which the view shows a room beyond.
const std::vector<Box> kOpenCorridor = {{-0.7, -0.6, 0.0, 1.5, 3.0},
                                        {-0.7, -0.6, 2.5, 3.2, 3.0},
                                        {0.6, 0.7, 0.0, 3.2, 3.0},
                                        {-0.7, 0.7, 3.0, 3.1, 3.0}};

Cell cellAhead(const ExploredGrid& g, double forward, double right) {
  return g.at(g.indexOf({right, -forward}));
}

}  // namespace

TEST(ExploredGrid, OpenFloorIsFreeUpToTheRangeAndUnknownBeyondAndBehind) {
  ExploredGrid g;
  g.integrate(render(64, {}), kCam, kCamH);
  for (double f : {0.5, 1.0, 2.0, 3.0, 3.6}) EXPECT_EQ(cellAhead(g, f, 0.0), Cell::Free) << f;
  EXPECT_EQ(cellAhead(g, 2.0, 1.5), Cell::Free);     // inside the 90° fan
  EXPECT_EQ(cellAhead(g, 1.0, 2.0), Cell::Unknown);  // outside it
  EXPECT_EQ(cellAhead(g, 4.6, 0.0), Cell::Unknown);
  EXPECT_EQ(cellAhead(g, -1.0, 0.0), Cell::Unknown);
  EXPECT_EQ(g.count(Cell::Occupied), 0);
  // The fan's edges and its far end are frontier.
  EXPECT_TRUE(g.frontier(g.indexOf({0.0, -3.9})) || g.frontier(g.indexOf({0.0, -3.7})));
  EXPECT_GT(g.frontierCount(), 10);
}

TEST(ExploredGrid, AWallStopsTheRaysAndALowBoxDoesNot) {
  ExploredGrid g;
  // A wall across the view 2.1 m ahead (mid-cell), and a 5 cm mat 1 m ahead (under obstacleMin).
  g.integrate(render(64, {{-10, 10, 2.1, 2.2, 3.0}, {-0.5, 0.5, 1.0, 1.4, 0.05}}), kCam, kCamH);
  EXPECT_EQ(cellAhead(g, 1.2, 0.0), Cell::Free);
  EXPECT_EQ(cellAhead(g, 1.6, 0.0), Cell::Free);
  EXPECT_EQ(cellAhead(g, 2.15, 0.0), Cell::Occupied);
  EXPECT_EQ(cellAhead(g, 2.15, 1.0), Cell::Occupied);
  EXPECT_EQ(cellAhead(g, 3.0, 0.0), Cell::Unknown);  // behind the wall
  // Along the wall nothing is frontier: the cells next to it are wall, not unknown.
  EXPECT_FALSE(g.frontier(g.indexOf({0.0, -1.9})));
  EXPECT_FALSE(g.frontier(g.indexOf({0.5, -1.9})));
}

TEST(ExploredGrid, AnObstacleCellStaysOneWhenALaterRayPassesThrough) {
  ExploredGrid g;
  g.integrate(render(64, {{-10, 10, 2.1, 2.2, 3.0}}), kCam, kCamH);
  ASSERT_EQ(cellAhead(g, 2.15, 0.0), Cell::Occupied);
  g.integrate(render(64, {}), kCam, kCamH);  // the same place seen open
  EXPECT_EQ(cellAhead(g, 2.15, 0.0), Cell::Occupied);
  EXPECT_EQ(cellAhead(g, 3.0, 0.0), Cell::Free);
}

TEST(ExploredGrid, WithHitVotesRaysThatPassReopenACellAndAWellSeenWallOutlastsAStrayPass) {
  ExploredGridConfig c;
  c.hitVotes = 2;
  // A cell a drifted pose once saw a wall in: the same place seen open again and again.
  ExploredGrid g(c);
  g.integrate(render(64, {{-10, 10, 2.1, 2.2, 3.0}}), kCam, kCamH);
  ASSERT_EQ(cellAhead(g, 2.15, 0.0), Cell::Occupied);
  g.integrate(render(64, {}), kCam, kCamH);  // one pass per ray weighs half a hit
  EXPECT_EQ(cellAhead(g, 2.15, 0.0), Cell::Occupied);
  g.integrate(render(64, {}), kCam, kCamH);
  g.integrate(render(64, {}), kCam, kCamH);
  EXPECT_EQ(cellAhead(g, 2.15, 0.0), Cell::Free);
  EXPECT_EQ(cellAhead(g, 3.0, 0.0), Cell::Free);
  // A wall seen many times is capped at 4 hits' worth: one open view does not clear it.
  ExploredGrid w(c);
  for (int i = 0; i < 10; ++i) w.integrate(render(64, {{-10, 10, 2.1, 2.2, 3.0}}), kCam, kCamH);
  w.integrate(render(64, {}), kCam, kCamH);
  EXPECT_EQ(cellAhead(w, 2.15, 0.0), Cell::Occupied);
  // ... and the cap bounds how long it takes: enough open views clear it.
  for (int i = 0; i < 10; ++i) w.integrate(render(64, {}), kCam, kCamH);
  EXPECT_EQ(cellAhead(w, 2.15, 0.0), Cell::Free);
  // The free floor in front of the wall stays free throughout.
  EXPECT_EQ(cellAhead(w, 1.2, 0.0), Cell::Free);
}

TEST(ExploredGrid, WithViewVotesAnImageVotesOncePerCellSoOpenViewsCountAgainstHitViews) {
  ExploredGridConfig c;
  c.hitVotes = 2;
  c.viewVotes = true;
  const std::vector<Box> wall = {{-10, 10, 2.1, 2.2, 3.0}};
  // One view of the wall: +2 for its cells, however many rays end there; each open view -1.
  ExploredGrid g(c);
  g.integrate(render(64, wall), kCam, kCamH);
  ASSERT_EQ(cellAhead(g, 2.15, 0.0), Cell::Occupied);
  g.integrate(render(64, {}), kCam, kCamH);
  EXPECT_EQ(cellAhead(g, 2.15, 0.0), Cell::Occupied);  // 2 - 1
  g.integrate(render(64, {}), kCam, kCamH);
  EXPECT_EQ(cellAhead(g, 2.15, 0.0), Cell::Free);  // 2 - 2
  // Ten views of the wall reach the cap, 4 × 2: eight open views clear it, seven do not.
  ExploredGrid w(c);
  for (int i = 0; i < 10; ++i) w.integrate(render(64, wall), kCam, kCamH);
  for (int i = 0; i < 7; ++i) w.integrate(render(64, {}), kCam, kCamH);
  EXPECT_EQ(cellAhead(w, 2.15, 0.0), Cell::Occupied);
  w.integrate(render(64, {}), kCam, kCamH);
  EXPECT_EQ(cellAhead(w, 2.15, 0.0), Cell::Free);
  EXPECT_EQ(cellAhead(w, 1.2, 0.0), Cell::Free);  // the floor before the wall throughout
}

TEST(ExploredGrid, WhereTheFloorEndsTheRaysStopWithAWallAndTheVoidIsNoFrontier) {
  // A terrace whose floor ends 2.05 m ahead; beyond it the rays hit nothing.
  const std::vector<Box> voidAhead = {{-100, 100, 2.05, 1000, 0}};
  ExploredGrid g;
  g.integrate(render(64, {}, voidAhead), kCam, kCamH);
  EXPECT_EQ(cellAhead(g, 1.2, 0.0), Cell::Free);
  EXPECT_EQ(cellAhead(g, 1.6, 0.0), Cell::Free);
  EXPECT_EQ(cellAhead(g, 2.1, 0.0), Cell::Occupied);
  EXPECT_EQ(cellAhead(g, 2.1, 0.5), Cell::Occupied);
  EXPECT_EQ(cellAhead(g, 3.0, 0.0), Cell::Unknown);
  EXPECT_FALSE(g.frontier(g.indexOf({0.0, -1.9})));
  EXPECT_FALSE(g.frontier(g.indexOf({0.5, -1.9})));

  // Off, the void reads as open floor, as before the option.
  ExploredGridConfig off;
  off.holeLength = 0.0;
  ExploredGrid o(off);
  o.integrate(render(64, {}, voidAhead), kCam, kCamH);
  EXPECT_EQ(cellAhead(o, 3.0, 0.0), Cell::Free);
  EXPECT_EQ(o.count(Cell::Occupied), 0);
}

TEST(ExploredGrid, AThresholdWithoutFloorShorterThanAHoleDoesNotStopTheRays) {
  // A 0.3 m strip without floor 1.6–1.9 m ahead, like a door sill between two room floors.
  ExploredGrid g;
  g.integrate(render(64, {}, {{-100, 100, 1.6, 1.9, 0}}), kCam, kCamH);
  for (double f : {1.2, 1.75, 2.5, 3.0}) EXPECT_EQ(cellAhead(g, f, 0.0), Cell::Free) << f;
  EXPECT_EQ(g.count(Cell::Occupied), 0);
}

TEST(ExploredGrid, TheWalkLeadsThroughFreeCellsToTheNearestFrontierAndNotBackToATriedOne) {
  // A corridor 1.2 m wide ending in a wall 3 m ahead; its left wall has a 1 m gap 1.5–2.5 m
  // ahead, through which the view shows a room beyond.
  const std::vector<Box> closed = {
      {-0.7, -0.6, 0.0, 3.2, 3.0}, {0.6, 0.7, 0.0, 3.2, 3.0}, {-0.7, 0.7, 3.0, 3.1, 3.0}};
  const std::vector<Box>& open = kOpenCorridor;
  ExploredGridConfig c;
  c.minFrontierDistance = 0.6;
  {
    ExploredGrid g(c);
    g.integrate(render(96, closed), kCam, kCamH);
    // The only unknown next to free space is behind the camera, nearer than a goal may be.
    EXPECT_TRUE(g.pathToFrontier(kCam.position(), {}).empty());
  }
  ExploredGrid g(c);
  g.integrate(render(96, open), kCam, kCamH);
  const std::vector<Vec2> path = g.pathToFrontier(kCam.position(), {});
  ASSERT_GE(path.size(), 2u);
  for (const Vec2& p : path) EXPECT_EQ(g.at(g.indexOf(p)), Cell::Free);
  for (std::size_t i = 1; i < path.size(); ++i)  // neighbouring cells
    EXPECT_LE(std::hypot(path[i].x - path[i - 1].x, path[i].z - path[i - 1].z),
              c.cellSize * std::sqrt(2.0) + 1e-9);
  // It ends at the gap's far side: left of the corridor, between 1.5 and 2.5 m ahead.
  const Vec2 end = path.back();
  EXPECT_TRUE(g.frontier(g.indexOf(end)));
  EXPECT_LT(end.x, -0.6);
  EXPECT_GT(-end.z, 1.3);
  EXPECT_LT(-end.z, 2.9);
  // With that goal tried, no frontier is left farther than triedRadius from it.
  const std::vector<Vec2> next = g.pathToFrontier(kCam.position(), {end});
  if (!next.empty()) {
    const Vec2 e = next.back();
    EXPECT_GE(std::hypot(e.x - end.x, e.z - end.z), c.triedRadius);
  }
}

TEST(ExploredGrid, TheJsonDumpListsTheCellsAndTheReachableGoalsAWalkWouldTake) {
  // The open corridor of the test above; the dump must say what the grid's own queries say.
  const std::vector<Box>& open = kOpenCorridor;
  ExploredGridConfig c;
  c.minFrontierDistance = 0.6;
  ExploredGrid g(c);
  g.integrate(render(96, open), kCam, kCamH);
  g.markBump(Pose2(0.0, -1.0, 0.0));
  const auto has = [](const Json& list, const ExploredGrid::Index& x) {
    for (const Json& e : list)
      if (e[0] == x.i && e[1] == x.k) return true;
    return false;
  };
  const Json j = toJson(g, kCam.position(), {});
  EXPECT_EQ(j["cellSize"], c.cellSize);
  EXPECT_EQ(j["free"].size(), static_cast<std::size_t>(g.count(Cell::Free)));
  EXPECT_EQ(j["occupied"].size(), static_cast<std::size_t>(g.count(Cell::Occupied)));
  EXPECT_EQ(j["frontier"].size(), static_cast<std::size_t>(g.frontierCount()));
  ASSERT_EQ(j["bumps"].size(), 1u);
  EXPECT_TRUE(has(j["bumps"], g.indexOf({0.0, -1.2})));      // bumpAhead in front of the pose
  EXPECT_TRUE(has(j["occupied"], g.indexOf({0.65, -2.0})));  // the right wall
  // Reachable: the corridor and the floor seen through the gap; not the wall, nor past it.
  const Vec2 end = g.pathToFrontier(kCam.position(), {}).back();  // beyond the gap
  EXPECT_TRUE(has(j["reachable"], g.indexOf({0.0, -2.0})));
  EXPECT_TRUE(has(j["reachable"], g.indexOf(end)));
  EXPECT_FALSE(has(j["reachable"], g.indexOf({0.65, -2.0})));
  EXPECT_FALSE(has(j["reachable"], g.indexOf({1.2, -2.0})));
  // The walk's goal is one of the goals; once it is tried, none is left near it.
  EXPECT_TRUE(has(j["goals"], g.indexOf(end)));
  for (const Json& e : j["goals"]) EXPECT_TRUE(g.frontier({e[0], e[1]}));
  const Json tried = toJson(g, kCam.position(), {end});
  EXPECT_LT(tried["goals"].size(), j["goals"].size());
  for (const Json& e : tried["goals"]) {
    const Vec2 p = g.centre({e[0], e[1]});
    EXPECT_GE(std::hypot(p.x - end.x, p.z - end.z), c.triedRadius);
  }
}

TEST(ExploredGrid, WithOccupiedCostAWalkCrossesAWallCellThatSealedADoorwayUntilItIsBumped) {
  // The corridor of the test above, its gap seen open from the start, then seen shut face-on
  // from 2 m along the corridor (as a wall drawn from a pose a cell off would paint it): the
  // room beyond stays free but is cut off.
  const std::vector<Box>& open = kOpenCorridor;
  // Facing -x from (0, -2): a point f ahead and r to the right is the map point (-f, -2 - r).
  const std::vector<Box> shut = {{-0.6, 0.6, 0.51, 0.74, 3.0}};
  const Pose2 inCorridor(0.0, -2.0, kPi / 2);
  ExploredGridConfig c;
  c.minFrontierDistance = 0.6;
  auto sealed = [&](const ExploredGridConfig& config) {
    ExploredGrid g(config);
    g.integrate(render(96, open), kCam, kCamH);
    g.integrate(render(96, shut), inCorridor, kCamH);
    return g;
  };
  EXPECT_TRUE(sealed(c).pathToFrontier(kCam.position(), {}).empty());  // the default: no way

  c.occupiedCost = 4;
  ExploredGrid g = sealed(c);
  std::vector<Vec2> path = g.pathToFrontier(kCam.position(), {});
  ASSERT_GE(path.size(), 2u);
  EXPECT_LT(path.back().x, -0.75);  // the goal lies beyond the wall
  auto occupiedOn = [&](const std::vector<Vec2>& p) {
    std::vector<ExploredGrid::Index> out;
    for (const Vec2& q : p)
      if (g.at(g.indexOf(q)) == Cell::Occupied) out.push_back(g.indexOf(q));
    return out;
  };
  // The first walk crosses one cell of the gap's wall.
  const auto first = occupiedOn(path);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_GT(g.centre(first[0]).x, -0.75);
  EXPECT_LT(g.centre(first[0]).x, -0.5);
  // Bumped cells are not crossed: bump the crossed cells each time (from the cell beside each,
  // facing it) until the way is shut again.
  int walks = 0;
  for (; !path.empty() && walks < 20; ++walks) {
    const auto onPath = occupiedOn(path);
    ASSERT_FALSE(onPath.empty()) << "walk " << walks;  // free cells alone never reach it
    for (const auto& cell : onPath) {
      EXPECT_FALSE(g.bumped(cell));
      const Vec2 at = g.centre(cell);
      g.markBump(Pose2(at.x + c.cellSize, at.z, kPi / 2));  // facing -x, 0.2 m short of it
      ASSERT_TRUE(g.bumped(cell));
    }
    path = g.pathToFrontier(kCam.position(), {});
  }
  EXPECT_TRUE(path.empty());
  EXPECT_GE(walks, 2);  // the gap is wider than one cell
  EXPECT_LT(walks, 20);
}

TEST(ExploredGrid, WithCrossViewsAWalkCrossesADoorwaySeenShutOnceButNotAWallSeenAgain) {
  // The doorway of the test above, seen open twice (so the corridor's own walls hold two
  // views' votes) and then shut from the corridor.
  const std::vector<Box> shut = {{-0.6, 0.6, 0.51, 0.74, 3.0}};
  const Pose2 inCorridor(0.0, -2.0, kPi / 2);
  ExploredGridConfig c;
  c.minFrontierDistance = 0.6;
  c.hitVotes = 2;
  c.viewVotes = true;
  c.occupiedCost = 4;
  c.crossViews = 1;
  auto seen = [&](const ExploredGridConfig& config, int shutViews) {
    ExploredGrid g(config);
    for (int i = 0; i < 2; ++i) g.integrate(render(96, kOpenCorridor), kCam, kCamH);
    for (int i = 0; i < shutViews; ++i) g.integrate(render(96, shut), inCorridor, kCamH);
    return g;
  };
  auto beyond = [](const std::vector<Vec2>& path) {
    return !path.empty() && path.back().x < -0.75;
  };
  // Shut by two views, 2 × 2 - 2 = 2 votes: one view's worth net, crossable.
  ExploredGrid g = seen(c, 2);
  ASSERT_EQ(g.at(g.indexOf({-0.6, -2.0})), Cell::Occupied);
  const std::vector<Vec2> path = g.pathToFrontier(kCam.position(), {});
  EXPECT_TRUE(beyond(path));
  int crossed = 0;  // it goes through the shut doorway, not round it
  for (const Vec2& p : path) crossed += g.at(g.indexOf(p)) == Cell::Occupied;
  EXPECT_GE(crossed, 1);
  // A third shut view makes it a wall seen twice net: closed, and the corridor's walls (two
  // views each) were never crossable, so no walk reaches beyond.
  EXPECT_FALSE(beyond(seen(c, 3).pathToFrontier(kCam.position(), {})));
  // Without crossViews the same cells stay crossable however often they were seen.
  ExploredGridConfig any = c;
  any.crossViews = 0;
  EXPECT_TRUE(beyond(seen(any, 3).pathToFrontier(kCam.position(), {})));
}

TEST(ExploredGrid, TheApproachWalkGoesRoundABumpedCellAndNeedsToGainAMetre) {
  ExploredGrid g;
  g.integrate(render(64, {}), kCam, kCamH);  // open floor: free up to the range ahead
  const Vec2 from{0.1, -0.1}, goal{0.1, -3.4};
  const auto straight = g.pathToward(from, goal);
  ASSERT_GE(straight.size(), 2u);
  EXPECT_EQ(g.indexOf(straight.back()).k, g.indexOf(goal).k);
  EXPECT_EQ(g.indexOf(straight.back()).i, g.indexOf(goal).i);
  for (const Vec2& p : straight) EXPECT_EQ(g.indexOf(p).i, 0) << p.z;  // a straight line
  // A blocked forward step at z = -1.0, heading along -z, marks the cell 0.2 m ahead.
  g.markBump(Pose2(0.1, -1.0, 0.0));
  const ExploredGrid::Index bump = g.indexOf({0.1, -1.2});
  ASSERT_TRUE(g.bumped(bump));
  EXPECT_EQ(g.bumpCount(), 1);
  EXPECT_EQ(g.at(bump), Cell::Free);  // the rays' cell is left as it was
  // At the back of its 0.25 m cell (z -1.0 to -0.75) the point 0.2 m ahead is still in it: the
  // cell the body stands in is never marked.
  g.markBump(Pose2(0.1, -0.76, 0.0));
  EXPECT_EQ(g.bumpCount(), 1);
  EXPECT_FALSE(g.bumped(g.indexOf({0.1, -0.76})));
  const auto round = g.pathToward(from, goal);
  ASSERT_GE(round.size(), 2u);
  EXPECT_EQ(g.indexOf(round.back()).k, g.indexOf(goal).k);
  bool sidestep = false;
  for (const Vec2& p : round) {
    const auto c = g.indexOf(p);
    EXPECT_FALSE(c.i == bump.i && c.k == bump.k) << p.x << ", " << p.z;
    sidestep = sidestep || c.i != 0;
  }
  EXPECT_TRUE(sidestep);
  // The frontier walk does not read the bumps.
  EXPECT_FALSE(g.pathToFrontier(from, {}).empty());
  // A goal the seen floor brings under a metre nearer gives no walk (behind the camera: the
  // nearest free cell is beside the start); one beyond the seen floor ends at its edge.
  EXPECT_TRUE(g.pathToward(from, {0.1, 1.5}).empty());
  EXPECT_FALSE(g.pathToward(from, {0.1, -1.6}).empty());  // 1.5 m ahead: a metre is gained
  const auto edge = g.pathToward(from, {0.1, -8.0});
  ASSERT_FALSE(edge.empty());
  EXPECT_EQ(g.at(g.indexOf(edge.back())), Cell::Free);
  EXPECT_LT(edge.back().z, -3.4);
  // Off: no mark.
  ExploredGridConfig off;
  off.bumpAhead = 0;
  ExploredGrid h(off);
  h.markBump(Pose2(0.1, -1.0, 0.0));
  EXPECT_EQ(h.bumpCount(), 0);
}

TEST(ExploredGrid, MaxDriftCutsTheRaysWhereThePoseSpreadWouldMoveACellTooFar) {
  ExploredGridConfig c;
  ExploredGrid off(c);
  EXPECT_TRUE(std::isinf(off.driftRange(5.0, 1.0)));  // off by default
  c.maxDrift = 0.25;
  ExploredGrid g(c);
  EXPECT_TRUE(std::isinf(g.driftRange(0.0, 0.0)));   // an exact pose
  EXPECT_NEAR(g.driftRange(0.05, 0.1), 2.0, 1e-12);  // 0.05 + 2 × 0.1 = 0.25
  EXPECT_EQ(g.driftRange(0.25, 0.0), 0.0);
  EXPECT_EQ(g.driftRange(std::nan(""), 0.0), 0.0);
  // Cut at 2 m: a wall 3.1 m ahead is not drawn, nor the floor before it past the cut.
  g.integrate(render(64, {{-10, 10, 3.1, 3.2, 3.0}}), kCam, kCamH, g.driftRange(0.05, 0.1));
  EXPECT_EQ(cellAhead(g, 1.0, 0.0), Cell::Free);
  EXPECT_EQ(cellAhead(g, 1.6, 0.0), Cell::Free);
  EXPECT_EQ(cellAhead(g, 2.6, 0.0), Cell::Unknown);
  EXPECT_EQ(cellAhead(g, 3.15, 0.0), Cell::Unknown);
  EXPECT_EQ(g.count(Cell::Occupied), 0);
  // Uncut, the same image draws the wall.
  ExploredGrid full(c);
  full.integrate(render(64, {{-10, 10, 3.1, 3.2, 3.0}}), kCam, kCamH);
  EXPECT_EQ(cellAhead(full, 3.15, 0.0), Cell::Occupied);
}
