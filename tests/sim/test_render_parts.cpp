// Tests of the renderer's parts introduced for speed, against geometry the tests place: the
// per-vertex light baked on the CPU, the occluder polygons (coplanar pairs merged), the coarse
// occlusion buffer, the shared scene buffer under many additions and removals, detail on
// structure as a switch, and the new RenderConfig fields.

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/json_util.h"
#include "core/common/rng.h"
#include "core/sim/render_camera.h"
#include "core/sim/render_lighting.h"
#include "core/sim/render_occlusion.h"
#include "core/sim/renderer.h"
#include "tests/sim/render_test_scenes.h"

using namespace toponav;
using namespace toponav::assets;
using namespace toponav::sim;
using namespace toponav::sim::testing;

namespace {

const float kIdentity3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

double lumaStd(const Observation& o, std::uint32_t id) {
  double sum = 0, sq = 0;
  int n = 0;
  for (std::size_t i = 0; i < o.ids.size(); ++i) {
    if (o.ids[i] != id) continue;
    const double y = (o.rgb[i * 3] + o.rgb[i * 3 + 1] + o.rgb[i * 3 + 2]) / 3.0;
    sum += y, sq += y * y, ++n;
  }
  return n ? std::sqrt(std::max(0.0, sq / n - (sum / n) * (sum / n))) : 0.0;
}

}  // namespace

TEST(BakeVertexLight, SunAndNearestRoomLightsOnBothSides) {
  LightRig rig;
  rig.sunDir = {0, 1, 0};
  rig.sun = 0.3f;
  rig.room = 0.8f;
  rig.falloff = 0.1f;
  rig.maxLights = 1;
  rig.roomLights = {{0, 2, 0}, {10, 2, 0}};  // 2 m above the vertex, and far away
  Vertex up;                                 // at the origin, normal +y
  std::vector<float> light;
  const Mat4 m = identityMat4();
  bakeVertexLight(rig, {up}, m, kIdentity3, light);
  ASSERT_EQ(light.size(), 2u);
  // Front: the sun straight on, the near light straight above at d = 2 (cos = 1), attenuated
  // by 1 / (1 + k d^2).
  EXPECT_NEAR(light[0], 0.3 + 0.8 / (1 + 0.1 * 4), 1e-5);
  EXPECT_NEAR(light[1], 0.0, 1e-6);  // the back faces down: neither reaches it
  // Both lights when allowed: the far one adds its grazing share (cos = 2 / sqrt(104)).
  rig.maxLights = 2;
  bakeVertexLight(rig, {up}, m, kIdentity3, light);
  const double d2 = 104, cosFar = 2 / std::sqrt(d2);
  EXPECT_NEAR(light[0], 0.3 + 0.8 / 1.4 + 0.8 * cosFar / (1 + 0.1 * d2), 1e-5);
  // Moving the vertex (by the model matrix) under the far light swaps which one is nearest.
  rig.maxLights = 1;
  bakeVertexLight(rig, {up}, poseMat4(10, 0, 0, 0), kIdentity3, light);
  EXPECT_NEAR(light[0], 0.3 + 0.8 / 1.4, 1e-5);
  // A vertex without a usable normal is lit as if it faced every light, on both sides.
  Vertex none;
  none.nx = none.ny = none.nz = 0;
  bakeVertexLight(rig, {none}, m, kIdentity3, light);
  EXPECT_NEAR(light[0], 0.3 + 0.8 / 1.4, 1e-5);
  EXPECT_FLOAT_EQ(light[0], light[1]);
}

TEST(OccluderPolygons, MergesCoplanarConvexPairsOnly) {
  // A unit square as two triangles sharing the diagonal: one quad, all four edges outline.
  const std::vector<float> square = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0};
  auto polys = occluderPolygons(square);
  ASSERT_EQ(polys.size(), 1u);
  EXPECT_EQ(polys[0].count, 4);
  EXPECT_EQ(polys[0].outline, 0xF);
  // The same square folded along its diagonal (one corner lifted): two triangles, the shared
  // diagonal not outline.
  std::vector<float> folded = square;
  folded[17] = 0.5f;  // (0, 1, 0) -> (0, 1, 0.5)
  polys = occluderPolygons(folded);
  ASSERT_EQ(polys.size(), 2u);
  for (const auto& p : polys) {
    EXPECT_EQ(p.count, 3);
    EXPECT_EQ(__builtin_popcount(p.outline), 2);
  }
  // A dart (the pair's union is not convex): two triangles.
  const std::vector<float> dart = {0, 0, 0, 1,    0.2f, 0, 0.3f, 0.3f, 0,
                                   0, 0, 0, 0.3f, 0.3f, 0, 0.2f, 1,    0};
  polys = occluderPolygons(dart);
  EXPECT_EQ(polys.size(), 2u);
}

TEST(OcclusionBuffer, CoarseCellsStayConservative) {
  // A wall 4 m ahead covering the left part of the view; boxes behind it, across its edge and
  // beside it. With cells of 1, 2, 4 and 8 pixels, a box counts as hidden only if it is hidden
  // at full resolution, and the ones far inside the wall's image are hidden at every size.
  const Intrinsics k = Intrinsics::fromHfov(128, 128, deg2rad(90.0));
  const RenderCamera cam(k, 0.05, 10.0, Pose2(), kCamH);
  const std::vector<float> wall = {-6, 0, -4, 0.5f, 0, -4, 0.5f, 3, -4,
                                   -6, 0, -4, 0.5f, 3, -4, -6,   3, -4};
  const auto polys = occluderPolygons(wall);
  const auto box = [](float x, float z, float h) {
    Aabb b;
    b.add(x - h, kCamH - h, z - h);
    b.add(x + h, kCamH + h, z + h);
    return b;
  };
  const Aabb behind = box(-2, -6, 0.3f), across = box(0.5f, -6, 0.3f), beside = box(2, -6, 0.3f);
  bool fine[3] = {};
  for (int cell : {1, 2, 4, 8}) {
    OcclusionBuffer ob;
    ob.begin(cam, k, 0.05, cell);
    ob.addOccluders(polys);
    ob.finish();
    const bool hidden[3] = {ob.occluded(behind), ob.occluded(across), ob.occluded(beside)};
    if (cell == 1)
      for (int i = 0; i < 3; ++i) fine[i] = hidden[i];
    for (int i = 0; i < 3; ++i)
      EXPECT_TRUE(!hidden[i] || fine[i]) << "cell " << cell << " box " << i;
    EXPECT_TRUE(hidden[0]) << "cell " << cell;
    EXPECT_FALSE(hidden[1]) << "cell " << cell;
    EXPECT_FALSE(hidden[2]) << "cell " << cell;
  }
}

TEST(OcclusionBuffer, CoarseNeverHidesWhatFullResolutionShows) {
  // Random slanted quads and boxes just behind their edges: a box hidden with coarse cells
  // must be hidden at one pixel per cell too.
  RandomStream rng(11);
  const Intrinsics k = Intrinsics::fromHfov(128, 128, deg2rad(90.0));
  const RenderCamera cam(k, 0.05, 10.0, Pose2(), kCamH);
  int hiddenFine = 0, checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const float z = -float(rng.uniform(2, 5));
    float c[4][2];  // a convex quad around the view axis: corners on a jittered circle
    for (int i = 0; i < 4; ++i) {
      const double a = kPi / 2 * i + rng.uniform(-0.5, 0.5), r = rng.uniform(0.8, 2.0);
      c[i][0] = float(r * std::cos(a)), c[i][1] = float(kCamH + r * std::sin(a));
    }
    const std::vector<float> quad = {c[0][0], c[0][1], z, c[1][0], c[1][1], z, c[2][0], c[2][1], z,
                                     c[0][0], c[0][1], z, c[2][0], c[2][1], z, c[3][0], c[3][1], z};
    const auto polys = occluderPolygons(quad);
    OcclusionBuffer fine;
    fine.begin(cam, k, 0.05, 1);
    fine.addOccluders(polys);
    fine.finish();
    for (int b = 0; b < 20; ++b) {
      // Boxes behind the quad, around one of its corners' directions.
      const int i = int(rng.index(4));
      const double t = rng.uniform(0.5, 1.05), depth = rng.uniform(1.3, 2.0);
      const float h = float(rng.uniform(0.02, 0.2));
      const float x = float(c[i][0] * t * depth), y = float(kCamH + (c[i][1] - kCamH) * t * depth);
      Aabb box;
      box.add(x - h, y - h, float(z * depth) - h);
      box.add(x + h, y + h, float(z * depth) + h);
      const bool f = fine.occluded(box);
      hiddenFine += f;
      ++checked;
      for (int cell : {2, 4, 8}) {
        OcclusionBuffer coarse;
        coarse.begin(cam, k, 0.05, cell);
        coarse.addOccluders(polys);
        coarse.finish();
        ASSERT_TRUE(f || !coarse.occluded(box)) << "trial " << trial << " cell " << cell;
      }
    }
  }
  EXPECT_GT(hiddenFine, checked / 10);
  EXPECT_LT(hiddenFine, checked * 9 / 10);
}

TEST(Renderer, ManyObjectsAddedAndRemovedKeepTheirIds) {
  // Enough objects to grow the shared vertex buffer and slot table, removed and added again:
  // every visible box still shows its own id where the test put it.
  Scene s = greyScene();
  RenderConfig cfg = plainConfig(96, 96);
  cfg.occlusionCulling = false;
  Renderer r(s, cfg);
  const Mesh sphere = sphereMesh(0.1f, 12, 12);  // 264 triangles, 169 vertices
  for (int round = 0; round < 3; ++round) {
    for (int id = 1; id <= 120; ++id) {
      const double x = -1.5 + 0.25 * ((id - 1) % 12), y = 0.4 + 0.2 * ((id - 1) / 12);
      ASSERT_TRUE(r.addObject(makeObject(id, sphere, poseMat4(x, y, -2.5, 0))));
    }
    Observation o;
    r.render(Pose2(), kCamH, o);
    for (int id = 1; id <= 120; ++id) {
      const Aabb b = r.objectBounds(id);
      EXPECT_GT(expectIdInsideBox(o, Pose2(), std::uint32_t(id), b, 0.02), 3) << "id " << id;
    }
    for (int id = 1; id <= 120; ++id) ASSERT_TRUE(r.removeObject(id));
    r.render(Pose2(), kCamH, o);
    for (std::uint32_t v : o.ids) ASSERT_EQ(v, 0u);
  }
}

TEST(Renderer, StructureDetailIsASwitch) {
  // The same detailed wall as furniture and as a Wall: structure stays flat unless asked for.
  Scene s = greyScene();
  s.materials[0].proceduralDetail = true;
  SceneObject wall = makeObject(1, wallMesh(0, 1.25f, -1.2f, 3, 3));
  RenderConfig cfg = plainConfig(128, 128);
  cfg.proceduralDetail = true;
  Observation o;
  {
    Renderer r(Scene(s), cfg);
    ASSERT_TRUE(r.addObject(wall));
    r.render(Pose2(), kCamH, o);
    EXPECT_GT(lumaStd(o, 1), 3.0);
  }
  wall.kind = ObjectKind::Wall;
  {
    Renderer r(Scene(s), cfg);
    ASSERT_TRUE(r.addObject(wall));
    r.render(Pose2(), kCamH, o);
    EXPECT_LT(lumaStd(o, 1), 0.5);
  }
  cfg.structureDetail = true;
  Renderer r(Scene(s), cfg);
  ASSERT_TRUE(r.addObject(wall));
  r.render(Pose2(), kCamH, o);
  EXPECT_GT(lumaStd(o, 1), 3.0);
}

TEST(RenderConfig, NewFieldsRoundTripAndValidate) {
  RenderConfig a;
  a.structureDetail = true;
  a.occlusionCells = 32;
  RenderConfig b;
  JsonReadContext ctx;
  fromJson(toJson(a), b, ctx);
  EXPECT_TRUE(ctx.warnings.empty());
  EXPECT_TRUE(b.structureDetail);
  EXPECT_EQ(b.occlusionCells, 32);
  EXPECT_EQ(toJson(b), toJson(a));
  RenderConfig bad;
  bad.occlusionCells = 0;
  try {
    checkRenderConfig(bad, "sim.json");
    FAIL() << "expected a LoadError";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.where(), "render.occlusionCells");
  }
}
