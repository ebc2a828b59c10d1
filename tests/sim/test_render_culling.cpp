// Renderer tests of what is drawn: frustum and occlusion culling, simplification and levels of
// detail, and the raw-triangle baseline that draws the very same triangles.

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/rng.h"
#include "core/sim/raw_baseline.h"
#include "core/sim/renderer.h"
#include "tests/sim/render_test_scenes.h"

using namespace toponav;
using namespace toponav::assets;
using namespace toponav::sim;
using namespace toponav::sim::testing;

TEST(Renderer, CullingCountsOnlyObjectsInView) {
  Scene s = greyScene();
  s.objects.push_back(makeObject(1, boxMesh(0.3f, 0.3f, 0.3f), poseMat4(0, 1, -3, 0)));
  s.objects.push_back(makeObject(2, boxMesh(0.3f, 0.3f, 0.3f), poseMat4(0, 1, 3, 0)));
  Renderer r(s, plainConfig());
  Observation o;
  r.render(Pose2(), kCamH, o);
  RenderStats st = r.lastStats();
  EXPECT_EQ(st.objectsDrawn, 1);
  EXPECT_EQ(st.objectsCulled, 1);
  EXPECT_EQ(st.trianglesDrawn, 12u);
  EXPECT_GT(idStats(o, 1).count, 0);
  r.render(Pose2(0, 0, kPi), kCamH, o);  // turned around
  st = r.lastStats();
  EXPECT_EQ(st.objectsDrawn, 1);
  EXPECT_GT(idStats(o, 2).count, 0);
  EXPECT_EQ(idStats(o, 1).count, 0);
  ASSERT_TRUE(r.setVisible(2, false));
  r.render(Pose2(0, 0, kPi), kCamH, o);
  st = r.lastStats();
  EXPECT_EQ(st.objectsDrawn, 0);
  EXPECT_EQ(st.objectsHidden, 1);
  EXPECT_EQ(idStats(o, 2).count, 0);
  EXPECT_FALSE(r.setVisible(99, true));
}

TEST(Renderer, SimplificationReducesADenseMeshButKeepsItsShape) {
  const double kDist = 1.5, kR = 0.6;
  Scene s = greyScene();
  s.objects.push_back(makeObject(9, sphereMesh(0.6f, 100, 100), poseMat4(0, kCamH, -kDist, 0)));
  const std::size_t full = s.objects[0].mesh.triangleCount();
  ASSERT_GT(full, 19000u);
  RenderConfig cfg = plainConfig(128, 128);
  Observation a, b;
  cfg.simplify = false;
  {
    Renderer r(s, cfg);
    r.render(Pose2(), kCamH, a);
    EXPECT_EQ(r.lastStats().trianglesDrawn, full);
  }
  cfg.simplify = true;
  Renderer r(s, cfg);
  r.render(Pose2(), kCamH, b);
  EXPECT_LT(r.lastStats().trianglesDrawn, full / 4);
  EXPECT_GT(r.lastStats().trianglesDrawn, 50u);
  const int na = idStats(a, 9).count, nb = idStats(b, 9).count;
  // Projected radius of the sphere, in pixels (fx = 64 at 128 px and 90°).
  const double discR = 64.0 * kR / std::sqrt(kDist * kDist - kR * kR);
  EXPECT_NEAR(na, kPi * discR * discR, 0.03 * na);
  EXPECT_NEAR(nb, na, 0.03 * na);
  // Depth inside the disc (away from the grazing silhouette) stays within the error bound.
  double maxDiff = 0;
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 128; ++u) {
      const std::size_t i = std::size_t(v) * 128 + u;
      if (std::hypot(u - 63.5, v - 63.5) > 0.75 * discR) continue;
      ASSERT_EQ(a.ids[i], 9u);
      ASSERT_EQ(b.ids[i], 9u);
      maxDiff = std::max(maxDiff, double(std::abs(a.depth[i] - b.depth[i])));
    }
  EXPECT_LT(maxDiff, 0.02);  // 1 % of the 1.2 m sphere is 1.2 cm
  // The simplified sphere still lies on the sphere: every pixel within a few cm of its surface.
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 128; ++u) {
      const std::size_t i = std::size_t(v) * 128 + u;
      if (b.ids[i] != 9) continue;
      const Point3 p = backProject(b.intrinsics, Pose2(), kCamH, u, v, b.depth[i]);
      const double rr =
          std::sqrt(p.x * p.x + (p.y - kCamH) * (p.y - kCamH) + (p.z + kDist) * (p.z + kDist));
      ASSERT_NEAR(rr, kR, 0.03);
    }
}

TEST(Renderer, FarObjectsDrawACoarserLevelOfDetail) {
  // The same dense sphere near and far: far away it draws fewer triangles, yet it still covers
  // the disc it should (the level's error is below a pixel there).
  Scene s = greyScene();
  s.objects.push_back(makeObject(9, sphereMesh(0.6f, 100, 100), poseMat4(0, kCamH, -1.5, 0)));
  s.objects.push_back(makeObject(8, sphereMesh(0.6f, 100, 100), poseMat4(0, kCamH, -6.0, 0)));
  RenderConfig cfg = plainConfig(128, 128);
  Renderer r(s, cfg);
  Observation o;
  ASSERT_TRUE(r.setVisible(8, false));
  r.render(Pose2(), kCamH, o);
  const std::size_t nearTriangles = r.lastStats().trianglesDrawn;
  ASSERT_TRUE(r.setVisible(8, true));
  ASSERT_TRUE(r.setVisible(9, false));
  r.render(Pose2(), kCamH, o);
  const std::size_t farTriangles = r.lastStats().trianglesDrawn;
  EXPECT_LT(farTriangles, nearTriangles);
  const double discR = 64.0 * 0.6 / std::sqrt(6.0 * 6.0 - 0.6 * 0.6);
  EXPECT_NEAR(idStats(o, 8).count, kPi * discR * discR, 0.1 * kPi * discR * discR);
  // With one level only, distance makes no difference.
  cfg.lodLevels = 1;
  Renderer single(s, cfg);
  single.setVisible(9, false);
  single.render(Pose2(), kCamH, o);
  EXPECT_EQ(single.lastStats().trianglesDrawn, nearTriangles);
}

TEST(Renderer, OcclusionCullingSkipsOnlyWhatWallsHide) {
  Scene s = greyScene();
  s.objects.push_back(wallWithWindow(1, -3, -6, 6, 0.5f, 1.5f));
  s.objects.push_back(
      makeObject(2, boxMesh(0.3f, 0.3f, 0.3f), poseMat4(-1.5, 1.2, -5, 0)));  // hidden
  s.objects.push_back(
      makeObject(3, boxMesh(0.3f, 0.3f, 0.3f), poseMat4(1.0, 1.5, -5, 0)));  // window
  s.objects.push_back(
      makeObject(4, boxMesh(0.3f, 0.3f, 0.3f), poseMat4(-0.5, 1.25, -2, 0)));  // front
  // Mostly behind the wall, its right end showing at the window's left edge.
  s.objects.push_back(makeObject(5, boxMesh(0.6f, 0.1f, 0.1f), poseMat4(0.3, 1.5, -4, 0)));
  // Only one pixel column shows: the window's left edge projects to u = 55.5 (fx = 48), the
  // box's near right corner to u = 56.3, so just the centres u = 56 see it.
  const double xr = (56.3 - 47.5) * 4.0 / 48.0, xl = -0.5;
  s.objects.push_back(makeObject(6, boxMesh(float(0.5 * (xr - xl)), 0.1f, 0.1f),
                                 poseMat4(0.5 * (xr + xl), 1.2, -4.1, 0)));
  RenderConfig cfg = plainConfig(96, 96);
  Renderer on(s, cfg);
  cfg.occlusionCulling = false;
  Renderer off(s, cfg);
  Observation a, b;
  on.render(Pose2(), kCamH, a);
  off.render(Pose2(), kCamH, b);
  EXPECT_EQ(on.lastStats().objectsOccluded, 1);
  EXPECT_EQ(on.lastStats().objectsDrawn, 5);
  EXPECT_EQ(off.lastStats().objectsDrawn, 6);
  EXPECT_EQ(on.lastStats().trianglesDrawn + 12, off.lastStats().trianglesDrawn);
  EXPECT_GT(idStats(a, 3).count, 10);  // seen through the window
  EXPECT_GT(idStats(a, 5).count, 0);
  const IdStats sliver = idStats(b, 6);
  EXPECT_GT(sliver.count, 0);
  EXPECT_DOUBLE_EQ(sliver.meanU, 56.0);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.rgb, b.rgb);
}

TEST(Renderer, OcclusionCullingNeverChangesTheImage) {
  // Random rooms of walls with windows and boxes around them, seen from random poses: culling
  // must skip objects yet give the very same images.
  RandomStream rng(7);
  int occluded = 0;
  for (int trial = 0; trial < 16; ++trial) {
    Scene s = greyScene();
    int id = 1;
    for (int w = 0; w < 4; ++w) {
      const float z = float(rng.uniform(-6, -1.5));
      const float hx = float(rng.uniform(-2, 1.5));
      SceneObject wall = wallWithWindow(id++, z, -5, 5, hx, hx + float(rng.uniform(0.1, 1.0)));
      const double yaw = rng.uniform(-0.8, 0.8);
      wall.transform = poseMat4(rng.uniform(-1, 1), 0, 0, yaw);
      wall = makeObject(wall.id, wall.mesh, wall.transform);
      wall.kind = ObjectKind::Wall;
      s.objects.push_back(wall);
    }
    for (int k = 0; k < 16; ++k) {
      const float h = float(rng.uniform(0.1, 0.5));
      s.objects.push_back(makeObject(id++, boxMesh(h, h, h),
                                     poseMat4(rng.uniform(-4, 4), rng.uniform(0.2, 2.3),
                                              rng.uniform(-9, -1), rng.uniform(-kPi, kPi))));
    }
    RenderConfig cfg = plainConfig(64 + trial * 4, 64);
    Renderer on(s, cfg);
    cfg.occlusionCulling = false;
    Renderer off(s, cfg);
    const Pose2 pose(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.4, 0.4));
    Observation a, b;
    on.render(pose, kCamH, a);
    off.render(pose, kCamH, b);
    occluded += on.lastStats().objectsOccluded;
    ASSERT_EQ(a.ids, b.ids) << "trial " << trial;
    ASSERT_EQ(a.depth, b.depth) << "trial " << trial;
  }
  EXPECT_GT(occluded, 10);
}

TEST(Renderer, RawBaselineDrawsTheSameTriangles) {
  Scene s = greyScene();
  Material glass;
  glass.opacity = 0.2f;
  s.materials.push_back(glass);
  s.objects.push_back(makeObject(1, wallMesh(0, 1, -4, 6, 3)));
  s.objects.push_back(makeObject(2, sphereMesh(0.5f, 60, 60), poseMat4(0.5, 1, -2.5, 0)));
  s.objects.push_back(makeObject(3, boxMesh(0.3f, 0.3f, 0.3f), poseMat4(0, 1, 3, 0)));  // behind
  s.objects.push_back(makeObject(4, wallMesh(-0.6f, 1.2f, -1.5f, 0.3f, 0.3f, 1)));      // glass
  Renderer r(s, plainConfig(96, 96));
  Observation a, b;
  const Pose2 pose(0.1, 0.2, 0.05);
  r.render(pose, kCamH, a);
  const RenderStats st = r.lastStats();
  EXPECT_EQ(st.objectsCulled, 1);
  EXPECT_EQ(st.objectsDrawn, 2);  // the glass quad has nothing left to draw
  EXPECT_EQ(idStats(a, 4).count, 0);
  RawTriangleBaseline base(r);
  base.prepare(pose, kCamH);
  EXPECT_EQ(base.triangleCount(), st.trianglesDrawn);
  base.draw(b);
  ASSERT_EQ(b.depth.size(), a.depth.size());
  ASSERT_EQ(b.rgb.size(), a.rgb.size());
  ASSERT_EQ(b.ids.size(), a.ids.size());
  // Same triangles, transformed on the CPU instead of in the shader: the same picture up to
  // rounding on silhouette pixels.
  std::size_t coverageDiff = 0, depthDiff = 0, covered = 0;
  for (std::size_t i = 0; i < a.depth.size(); ++i) {
    covered += a.ids[i] != 0;
    coverageDiff += (a.ids[i] != 0) != (b.ids[i] != 0);
    depthDiff += std::abs(a.depth[i] - b.depth[i]) > 1e-3f;
  }
  EXPECT_GT(covered, a.ids.size() / 2);
  EXPECT_LE(coverageDiff, a.ids.size() / 200);
  EXPECT_LE(depthDiff, a.ids.size() / 200);
  // The renderer's state survives the baseline's use of the shared context.
  Observation c;
  r.render(pose, kCamH, c);
  EXPECT_EQ(c.ids, a.ids);
  EXPECT_EQ(c.rgb, a.rgb);
}
