// The fence around a terrace without walls: the collision world stops the agent at it, so the
// simulator also draws it where no wall stands, and the depth image sees it where the test
// placed the room's outline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/common/json_util.h"
#include "core/sim/nav_grid.h"
#include "core/sim/simulator.h"
#include "tests/sim/render_test_scenes.h"

using namespace toponav;
using namespace toponav::sim;

namespace {

/// A 4 × 3 m terrace (x 0–4, z 0–3) with one wall along its west side (x −0.1–0), no mesh.
assets::Scene terrace() {
  assets::Scene s = sim::testing::greyScene();
  assets::Room r;
  r.name = "Terrace";
  r.polygon = {{0.0, 0.0}, {4.0, 0.0}, {4.0, 3.0}, {0.0, 3.0}};
  s.rooms = {r};
  assets::SceneObject wall;
  wall.id = 1;
  wall.kind = assets::ObjectKind::Wall;
  assets::Footprint f;
  f.cx = -0.05;
  f.cz = 1.5;
  f.halfWidth = 0.05;
  f.halfDepth = 1.5;
  f.yMax = 2.5;
  wall.collision = {f};
  s.objects = {wall};
  return s;
}

/// Total length of the vertical faces whose normal is n.
double faceLength(const assets::Mesh& m, Vec2 n) {
  double total = 0.0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const auto& a = m.vertices[m.indices[t]];
    if (a.ny != 0.0f || std::abs(a.nx - n.x) > 1e-6 || std::abs(a.nz - n.z) > 1e-6) continue;
    // Two triangles per face: count the one holding the face's bottom edge (a, b at y = 0).
    const auto& b = m.vertices[m.indices[t + 1]];
    if (a.py == 0.0f && b.py == 0.0f) total += std::hypot(b.px - a.px, b.pz - a.pz);
  }
  return total;
}

}  // namespace

TEST(Fence, FacesStandOnTheIndoorBoundaryWhereNoWallIs) {
  const assets::Scene s = terrace();
  const NavGrid g(s);
  const double cs = g.config().cellSize, margin = g.config().roomMargin;
  const assets::Mesh m = g.fenceFaces(s.objects, 2.5, 0.5);
  ASSERT_FALSE(m.parts.empty());
  EXPECT_EQ(m.parts[0].indexCount, m.indices.size());
  // No face towards the west wall; the east side is open along its whole outline.
  EXPECT_EQ(faceLength(m, {1.0, 0.0}), 0.0);
  EXPECT_NEAR(faceLength(m, {-1.0, 0.0}), 3.0 + 2 * margin, 2 * cs);
  // North and south: open except within 0.5 m of the wall.
  EXPECT_NEAR(faceLength(m, {0.0, 1.0}), 4.0 + margin - 0.5, 2 * cs);
  EXPECT_NEAR(faceLength(m, {0.0, -1.0}), 4.0 + margin - 0.5, 2 * cs);
  for (std::size_t t = 0; t < m.indices.size(); t += 6) {  // two triangles per quad
    const auto& a = m.vertices[m.indices[t]];
    const auto& b = m.vertices[m.indices[t + 1]];
    if (a.ny != 0.0f) continue;  // the skirt below the floor
    // Indoors on the normal's side of the face's middle, outdoors on the other.
    const Vec2 mid{0.5 * (a.px + b.px), 0.5 * (a.pz + b.pz)};
    EXPECT_TRUE(g.indoors(g.cellOf({mid.x + 0.5 * cs * a.nx, mid.z + 0.5 * cs * a.nz})));
    EXPECT_FALSE(g.indoors(g.cellOf({mid.x - 0.5 * cs * a.nx, mid.z - 0.5 * cs * a.nz})));
    // The fence cell behind it lies more than 0.5 m from the wall (x −0.1–0, z 0–3).
    const GridCell out = g.cellOf({mid.x - 0.5 * cs * a.nx, mid.z - 0.5 * cs * a.nz});
    const Vec2 c = g.cellCentre(out);
    const double dx = std::max({-0.1 - c.x, 0.0, c.x}), dz = std::max({-c.z, 0.0, c.z - 3.0});
    EXPECT_GT(std::hypot(dx, dz), 0.5) << c.x << "," << c.z;
  }
  // Walls on every side: nothing to draw.
  assets::Scene closed = terrace();
  for (auto [cx, cz, hw, hd] :
       {std::array<double, 4>{4.05, 1.5, 0.05, 1.5}, std::array<double, 4>{2.0, -0.05, 2.0, 0.05},
        std::array<double, 4>{2.0, 3.05, 2.0, 0.05}}) {
    assets::Footprint f;
    f.cx = cx, f.cz = cz, f.halfWidth = hw, f.halfDepth = hd, f.yMax = 2.5;
    closed.objects[0].collision.push_back(f);
  }
  EXPECT_TRUE(NavGrid(closed).fenceFaces(closed.objects, 2.5, 0.5).indices.empty());
}

TEST(Fence, TheDepthImageSeesItWhereTheAgentIsStopped) {
  SimConfig c;
  c.render.width = c.render.height = 65;
  c.actuation = c.actuation.noiseless();
  const auto centreDepth = [](Simulator& sim, const Pose2& p) {
    sim.reset(p, 1);
    const Observation& o = sim.observation();
    return o.depth[std::size_t(o.height() / 2) * o.width() + o.width() / 2];
  };
  Simulator shown(terrace(), c);
  // Facing north (−z) from z = 1.5: the face stands just beyond the outline's margin.
  const double d = centreDepth(shown, Pose2(2.0, 1.5, 0.0));
  const double margin = shown.navGrid().config().roomMargin;
  EXPECT_NEAR(d, 1.5 + margin, shown.navGrid().config().cellSize + 1e-3);
  // Its ids are structure, not an object the agent maps.
  const Observation& o = shown.observation();
  const std::uint32_t id = o.ids[std::size_t(o.height() / 2) * o.width() + o.width() / 2];
  EXPECT_NE(id, 0u);
  EXPECT_TRUE(std::binary_search(o.structureIds.begin(), o.structureIds.end(), id));
  const assets::SceneObject* fence = shown.scene().object(int(id));
  ASSERT_NE(fence, nullptr);
  EXPECT_EQ(fence->kind, assets::ObjectKind::Wall);
  // Walking north stops about the agent's radius short of what the camera sees.
  shown.reset(Pose2(2.0, 1.5, 0.0), 1);
  for (int k = 0; k < 12; ++k) shown.step(Action::MoveForward);
  EXPECT_NEAR(shown.truePose().z(), -margin + c.agent.radius, c.navGrid.cellSize + 0.01);
  // Facing west, at the wall that has no mesh: the fence is not drawn there.
  EXPECT_EQ(centreDepth(shown, Pose2(1.0, 1.5, kPi / 2)), 0.0f);
  // Invisible, as before: the void.
  c.fence.visible = false;
  Simulator hidden(terrace(), c);
  EXPECT_EQ(centreDepth(hidden, Pose2(2.0, 1.5, 0.0)), 0.0f);
}

TEST(Fence, ConfigRoundTripAndBadValues) {
  FenceConfig c;
  c.visible = false;
  c.wallClearance = 1.25;
  FenceConfig d;
  JsonReadContext ctx;
  fromJson(toJson(c), d, ctx);
  EXPECT_EQ(d.visible, c.visible);
  EXPECT_EQ(d.wallClearance, c.wallClearance);
  EXPECT_TRUE(ctx.warnings.empty());
  SimConfig bad;
  bad.fence.wallClearance = -1.0;
  EXPECT_THROW(Simulator(terrace(), bad), LoadError);
}
