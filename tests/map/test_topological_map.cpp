#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/map/topological_map.h"

using namespace toponav;
using namespace toponav::map;

namespace {

double dist(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.z - b.z); }

const Edge* edgeBetween(const TopologicalMap& m, int a, int b) {
  for (const Edge& e : m.node(a).edges)
    if (e.to == b) return &e;
  return nullptr;
}

/// Answers from a wall segment the test places: a segment is clear iff it does not cross it.
class WallView : public FreeSpace {
 public:
  WallView(Vec2 a, Vec2 b) : a_(a), b_(b) {}
  bool clear(const Vec2& p, const Vec2& q) const override { return !crosses(p, q, a_, b_); }
  static bool crosses(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
    auto orient = [](const Vec2& o, const Vec2& u, const Vec2& v) {
      return (u.x - o.x) * (v.z - o.z) - (u.z - o.z) * (v.x - o.x);
    };
    const double d1 = orient(a, b, p), d2 = orient(a, b, q);
    const double d3 = orient(p, q, a), d4 = orient(p, q, b);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
  }

 private:
  Vec2 a_, b_;
};

class OpenView : public FreeSpace {
 public:
  bool clear(const Vec2&, const Vec2&) const override { return true; }
};

/// Walks straight from `from` to `to` in steps of `step` metres (both ends included).
void walk(TopologicalMap& m, Vec2 from, Vec2 to, double step, int& t, const FreeSpace* view) {
  const double len = dist(from, to);
  const int n = static_cast<int>(std::lround(len / step));
  for (int i = 0; i <= n; ++i) {
    const double s = n == 0 ? 0.0 : static_cast<double>(i) / n;
    m.addPose(Pose2(from.x + s * (to.x - from.x), from.z + s * (to.z - from.z), 0.0), t++, view);
  }
}

}  // namespace

TEST(TopologicalMap, ShortestPathOnAQuadrilateralWithADiagonal) {
  MapConfig cfg;
  cfg.linkRadius = 0.5;  // corners are farther apart: only the walked edges exist
  TopologicalMap m(cfg);
  const Vec2 A{0, 0}, B{2, 0}, C{2.5, -1}, D{0, -1.5}, E{4, -1};
  int t = 0;
  for (const Vec2& p : {A, B, C, D, A, C, E}) m.addPose(Pose2(p.x, p.z, 0.0), t++);
  ASSERT_EQ(m.nodeCount(), 5);  // A and C were revisited
  EXPECT_EQ(m.edgeCount(), 6);  // AB BC CD DA, the diagonal AC, CE
  EXPECT_EQ(m.node(0).visits, 2);
  EXPECT_EQ(m.node(2).visits, 2);

  double len = 0;
  // B to D: round A (2 + 1.5) beats round C.
  EXPECT_EQ(m.shortestPath(1, 3, &len), (std::vector<int>{1, 0, 3}));
  EXPECT_NEAR(len, dist(B, A) + dist(A, D), 1e-12);
  EXPECT_LT(len, dist(B, C) + dist(C, D));
  // A to E: the diagonal beats A-B-C.
  EXPECT_EQ(m.shortestPath(0, 4, &len), (std::vector<int>{0, 2, 4}));
  EXPECT_NEAR(len, dist(A, C) + dist(C, E), 1e-12);
  EXPECT_EQ(m.shortestPath(3, 3, &len), (std::vector<int>{3}));
  EXPECT_EQ(len, 0.0);

  const std::vector<double> d = m.distancesFrom(0);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0], 0.0);
  EXPECT_NEAR(d[1], dist(A, B), 1e-12);
  EXPECT_NEAR(d[2], dist(A, C), 1e-12);
  EXPECT_NEAR(d[3], dist(A, D), 1e-12);
  EXPECT_NEAR(d[4], dist(A, C) + dist(C, E), 1e-12);

  EXPECT_EQ(m.nearestNode({2.4, -0.8}), 2);
}

TEST(TopologicalMap, NodesOutsideTheMapHaveNoPath) {
  // Every node after the first is walked-linked to its predecessor, so addPose alone cannot
  // make an unreachable node; what a caller can get wrong is an index.
  TopologicalMap m;
  double len = 0;
  EXPECT_TRUE(m.shortestPath(0, 0, &len).empty());
  EXPECT_EQ(m.nearestNode({0, 0}), -1);
  m.addPose(Pose2(), 0);
  m.addPose(Pose2(1, 0, 0), 1);
  EXPECT_TRUE(m.shortestPath(0, 7, &len).empty());
  EXPECT_TRUE(std::isinf(len));
  const std::vector<double> d = m.distancesFrom(-1);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_TRUE(std::isinf(d[0]) && std::isinf(d[1]));
}

TEST(TopologicalMap, PosesWithinMergeRadiusMergeIntoTheNearestNode) {
  MapConfig cfg;
  cfg.mergeRadius = 0.2;
  TopologicalMap m(cfg);
  EXPECT_EQ(m.currentNode(), -1);
  EXPECT_EQ(m.addPose(Pose2(0, 0, 0), 0), 0);
  EXPECT_EQ(m.addPose(Pose2(0.15, 0, 1.0), 1), 0);  // within 0.2: revisit
  EXPECT_EQ(m.node(0).visits, 2);
  EXPECT_EQ(m.node(0).pose.x(), 0.0);  // the first visit's pose is kept
  EXPECT_EQ(m.node(0).pose.yaw(), 0.0);
  EXPECT_EQ(m.addPose(Pose2(0.35, 0, 0), 2), 1);  // 0.35 from node 0: new
  EXPECT_EQ(m.node(1).firstStep, 2);
  EXPECT_EQ(m.node(1).visits, 1);
  // Within 0.2 of both: the nearer one (node 1 at 0.16, node 0 at 0.19).
  EXPECT_EQ(m.addPose(Pose2(0.19, 0, 0), 3), 1);
  EXPECT_EQ(m.node(1).visits, 2);
  EXPECT_EQ(m.currentNode(), 1);
  EXPECT_EQ(m.nodeCount(), 2);
  EXPECT_EQ(m.edgeCount(), 1);  // one walked edge, no self-edge, no duplicate
  m.clear();
  EXPECT_EQ(m.nodeCount(), 0);
  EXPECT_EQ(m.currentNode(), -1);
}

TEST(TopologicalMap, GridLookupsMatchBruteForceOnALongRandomWalk) {
  MapConfig cfg;
  TopologicalMap m(cfg);
  OpenView open;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> turn(-0.6, 0.6);
  double x = 0, z = 0, yaw = 0;
  for (int t = 0; t < 2000; ++t) {
    yaw += turn(gen);
    x -= 0.25 * std::sin(yaw);
    z -= 0.25 * std::cos(yaw);
    if (std::abs(x) > 6 || std::abs(z) > 6) yaw += kPi;  // stay in a 12 m room, revisiting
    // The node addPose must pick: the nearest within mergeRadius, else a new one.
    int expect = m.nodeCount();
    double best = cfg.mergeRadius;
    for (const BackboneNode& n : m.nodes()) {
      const double d = dist(n.pose.position(), {x, z});
      if (d <= best && (expect == m.nodeCount() || d < best)) best = d, expect = n.index;
    }
    ASSERT_EQ(m.addPose(Pose2(x, z, yaw), t, &open), expect) << "step " << t;
  }
  ASSERT_GT(m.nodeCount(), 300);
  // Every pair within linkRadius was examined when the later node appeared; all are clear here.
  for (int i = 0; i < m.nodeCount(); ++i) {
    for (int j = i + 1; j < m.nodeCount(); ++j) {
      const double d = dist(m.node(i).pose.position(), m.node(j).pose.position());
      if (d <= cfg.linkRadius) {
        ASSERT_NE(edgeBetween(m, i, j), nullptr) << i << "-" << j;
      }
    }
  }
  for (const BackboneNode& n : m.nodes())
    for (const Edge& e : n.edges) {
      EXPECT_NE(e.to, n.index);
      EXPECT_NEAR(e.length, dist(n.pose.position(), m.node(e.to).pose.position()), 1e-12);
    }
}

TEST(TopologicalMap, PatchesKeepTheBiggest) {
  auto patch = [](int area) {
    Patch p;
    p.size = 1;
    p.rgb = {1, 2, 3};
    p.sourceArea = area;
    return p;
  };
  std::vector<Patch> ps;
  EXPECT_TRUE(offerPatch(ps, patch(10), 2));
  EXPECT_TRUE(offerPatch(ps, patch(20), 2));
  EXPECT_TRUE(offerPatch(ps, patch(15), 2));  // replaces the 10
  ASSERT_EQ(ps.size(), 2u);
  EXPECT_EQ(ps[0].sourceArea, 15);
  EXPECT_EQ(ps[1].sourceArea, 20);
  EXPECT_FALSE(offerPatch(ps, patch(5), 2));   // smaller than all: dropped
  EXPECT_FALSE(offerPatch(ps, patch(15), 2));  // not bigger than the smallest: dropped
  EXPECT_EQ(ps[0].sourceArea, 15);
  EXPECT_FALSE(offerPatch(ps, patch(99), 0));

  // Through the map: a known object keeps its position, gathers patches and sightings.
  MapConfig cfg;
  cfg.maxPatches = 2;
  TopologicalMap m(cfg);
  m.addPose(Pose2(), 0);
  m.addPose(Pose2(1, 0, 0), 1);
  m.addPose(Pose2(2, 0, 0), 2);
  EXPECT_TRUE(m.writeObject(9, {1, 1, 1}, patch(10), 2, 5));
  EXPECT_FALSE(m.writeObject(9, {7, 7, 7}, patch(30), 0, 6));
  EXPECT_TRUE(m.updateKnownObject(9, patch(20), 2));
  EXPECT_FALSE(m.updateKnownObject(4, patch(20), 2));
  const ObjectNode* o = m.object(9);
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->position.x, 1.0);
  EXPECT_EQ(o->firstStep, 5);
  EXPECT_EQ(o->seenFrom, (std::vector<int>{0, 2}));  // ascending, unique
  ASSERT_EQ(o->patches.size(), 2u);
  EXPECT_EQ(o->patches[0].sourceArea + o->patches[1].sourceArea, 50);  // 30 and 20 kept
  EXPECT_FALSE(m.knows(4));
  EXPECT_EQ(m.objects().size(), 1u);
}

TEST(TopologicalMap, NoEdgeCrossesAWallYetNearNodesOnOneSideAreLinked) {
  // A wall along x = 0 from z = 0.5 to z = -2.6; the agent walks up its left side, through the
  // gap beyond its end and back down its right side, 0.5 m from the other side throughout.
  const Vec2 w0{0, 0.5}, w1{0, -2.6};
  WallView view(w0, w1);
  TopologicalMap m;
  int t = 0;
  walk(m, {-0.25, 0}, {-0.25, -3.0}, 0.25, t, &view);
  walk(m, {0.0, -3.0}, {0.25, -3.0}, 0.25, t, &view);
  walk(m, {0.25, -2.75}, {0.25, 0}, 0.25, t, &view);
  ASSERT_EQ(m.nodeCount(), 13 + 2 + 12);
  const double r = m.config().linkRadius;
  int crossingPairs = 0, seen = 0;
  for (int i = 0; i < m.nodeCount(); ++i) {
    for (int j = i + 1; j < m.nodeCount(); ++j) {
      const Vec2 a = m.node(i).pose.position(), b = m.node(j).pose.position();
      const bool crosses = WallView::crosses(a, b, w0, w1);
      const Edge* e = edgeBetween(m, i, j);
      if (crosses) {
        EXPECT_EQ(e, nullptr) << i << "-" << j << " crosses the wall";
        crossingPairs += dist(a, b) <= r;
      } else if (dist(a, b) <= r) {
        ASSERT_NE(e, nullptr) << i << "-" << j << " is near and clear";
        seen += e->kind == EdgeKind::Seen;
      }
    }
  }
  EXPECT_GT(crossingPairs, 10);  // many pairs were near enough across the wall
  EXPECT_GT(seen, 0);            // and the view linked some across the gap
  // The route between the two bottom nodes runs round the wall.
  double len = 0;
  const int left = m.nearestNode({-0.25, 0}), right = m.nearestNode({0.25, 0});
  EXPECT_FALSE(m.shortestPath(left, right, &len).empty());
  EXPECT_GT(len, 2 * 2.6);
}

TEST(TopologicalMap, DetourEdgeCutsAnLCornerButNotAUTurnRoundAWall) {
  TopologicalMap m;
  int t = 0;
  walk(m, {0, 0.75}, {0, 0}, 0.25, t, nullptr);
  walk(m, {0.25, 0}, {0.75, 0}, 0.25, t, nullptr);
  const int a = m.nearestNode({0, 0.5}), b = m.nearestNode({0.5, 0});
  const Edge* e = edgeBetween(m, a, b);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->kind, EdgeKind::Detour);
  EXPECT_NEAR(e->length, std::sqrt(0.5), 1e-12);
  double len = 0;
  m.shortestPath(a, b, &len);
  EXPECT_NEAR(len, std::sqrt(0.5), 1e-12);
  // 0.9 m apart: beyond linkRadius, no shortcut.
  EXPECT_EQ(edgeBetween(m, m.nearestNode({0, 0.75}), m.nearestNode({0.5, 0})), nullptr);

  // A U-turn round a 3 m wall: the ends are 0.5 m apart but 6.5 m apart by the walked route.
  TopologicalMap u;
  t = 0;
  walk(u, {-0.25, 0}, {-0.25, -3.0}, 0.25, t, nullptr);
  walk(u, {0.0, -3.0}, {0.25, -3.0}, 0.25, t, nullptr);
  walk(u, {0.25, -2.75}, {0.25, 0}, 0.25, t, nullptr);
  const int l = u.nearestNode({-0.25, 0}), r = u.nearestNode({0.25, 0});
  EXPECT_EQ(edgeBetween(u, l, r), nullptr);
  u.shortestPath(l, r, &len);
  // Round the wall's end, cutting both top corners: (-0.25, -2.5) to (0, -3) and on to
  // (0.25, -2.5) are 0.56 m straight, 0.75 m walked.
  EXPECT_NEAR(len, 2.5 + 2 * std::hypot(0.25, 0.5) + 2.5, 1e-9);
  for (const BackboneNode& n : u.nodes())
    for (const Edge& e2 : n.edges)
      EXPECT_FALSE(
          WallView::crosses(n.pose.position(), u.node(e2.to).pose.position(), {0, 0.5}, {0, -2.6}));
}

TEST(TopologicalMap, WalkingAlongASeenEdgeMakesItWalked) {
  OpenView open;
  TopologicalMap m;
  m.addPose(Pose2(0, 0, 0), 0, &open);
  m.addPose(Pose2(0.7, 0, 0), 1, &open);
  m.addPose(Pose2(0.7, -0.6, 0), 2, &open);
  m.addPose(Pose2(0, -0.6, 0), 3, &open);  // 0.6 from node 0, 2.0 by the walked route
  const Edge* e = edgeBetween(m, 3, 0);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->kind, EdgeKind::Seen);
  const int edges = m.edgeCount();
  EXPECT_EQ(m.addPose(Pose2(0.05, 0, 0), 4, &open), 0);  // steps back to node 0
  EXPECT_EQ(m.edgeCount(), edges);                       // no duplicate
  EXPECT_EQ(edgeBetween(m, 3, 0)->kind, EdgeKind::Walked);
  EXPECT_EQ(edgeBetween(m, 0, 3)->kind, EdgeKind::Walked);
}

TEST(TopologicalMap, ConfigRoundTripsThroughJson) {
  MapConfig c;
  c.mergeRadius = 0.3;
  c.linkRadius = 1.1;
  c.maxDetour = 2.5;
  c.maxPatches = 7;
  const Json j = toJson(c);
  MapConfig back;
  JsonReadContext ctx;
  fromJson(j, back, ctx);
  EXPECT_TRUE(ctx.warnings.empty());
  EXPECT_EQ(back.mergeRadius, c.mergeRadius);
  EXPECT_EQ(back.linkRadius, c.linkRadius);
  EXPECT_EQ(back.maxDetour, c.maxDetour);
  EXPECT_EQ(back.maxPatches, c.maxPatches);
  EXPECT_EQ(toJson(back), j);
  Json bad = j;
  bad["maxPatches"] = 1.5;
  EXPECT_THROW(fromJson(bad, back, ctx), LoadError);
}
