// Renderer tests of the image itself, on scenes built here (quads, boxes), checked against the
// geometry the test placed: depth and ids back-project (with Intrinsics and the camera pose)
// onto it; plus textures, procedural detail, lighting, scene edits and the config.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/json_util.h"
#include "core/sim/offscreen_context.h"
#include "core/sim/renderer.h"
#include "tests/sim/render_test_scenes.h"

using namespace toponav;
using namespace toponav::assets;
using namespace toponav::sim;
using namespace toponav::sim::testing;

TEST(Renderer, PlanarDepthOnAWallFacingTheCamera) {
  const double d = 3.0;
  Scene s = greyScene();
  s.objects.push_back(makeObject(1, wallMesh(0, 1, float(-d), 10, 5)));
  Renderer r(s, plainConfig(97, 97));
  Observation o;
  const Pose2 pose(0, 0, 0);
  r.render(pose, kCamH, o);
  ASSERT_EQ(o.width(), 97);
  ASSERT_EQ(o.rgb.size(), 97u * 97 * 3);
  const Intrinsics k = Intrinsics::fromHfov(97, 97, deg2rad(90.0));
  EXPECT_DOUBLE_EQ(o.intrinsics.fx, k.fx);
  EXPECT_DOUBLE_EQ(o.intrinsics.cx, k.cx);
  const auto at = [&](int u, int v) { return o.depth[std::size_t(v) * 97 + u]; };
  EXPECT_NEAR(at(48, 48), d, 0.01 * d);
  EXPECT_NEAR(at(5, 90), d, 0.01 * d);  // planar depth, not the ray length (which is 1.6 d)
  EXPECT_NEAR(at(90, 3), d, 0.01 * d);
  for (int v = 0; v < 97; ++v)
    for (int u = 0; u < 97; ++u) {
      ASSERT_EQ(o.ids[std::size_t(v) * 97 + u], 1u);
      const Point3 p = backProject(o.intrinsics, pose, kCamH, u, v, at(u, v));
      ASSERT_NEAR(p.z, -d, 0.01 * d) << u << "," << v;
    }
}

TEST(Renderer, PixelCentresFollowTheIntrinsicsToASubPixel) {
  // A quad whose edges project to u = 20.15 and 70.85, v = 10.15 and 50.85 (Intrinsics model):
  // a pixel is covered iff its centre (u, v) lies inside, so a shift of 0.2 px shows.
  const int w = 96, h = 64;
  const Intrinsics k = Intrinsics::fromHfov(w, h, deg2rad(90.0));
  const double d = 2.0;
  const auto x = [&](double u) { return float((u - k.cx) * d / k.fx); };
  const auto y = [&](double v) { return float(kCamH - (v - k.cy) * d / k.fy); };
  Mesh m;
  const std::array<float, 3> c[4] = {{x(20.15), y(50.85), float(-d)},
                                     {x(70.85), y(50.85), float(-d)},
                                     {x(70.85), y(10.15), float(-d)},
                                     {x(20.15), y(10.15), float(-d)}};
  addQuad(m, c, 0);
  Scene s = greyScene();
  s.objects.push_back(makeObject(1, m));
  Renderer r(s, plainConfig(w, h));
  Observation o;
  r.render(Pose2(), kCamH, o);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const bool expected = u >= 21 && u <= 70 && v >= 11 && v <= 50;
      ASSERT_EQ(o.ids[std::size_t(v) * w + u] == 1u, expected) << "pixel " << u << "," << v;
    }
}

TEST(Renderer, ProjectionMatchesIntrinsicsOffAxisAndWithYaw) {
  // A box seen from a turned, displaced camera: all its pixels land inside its world box.
  Scene s = greyScene();
  const Pose2 pose(1.0, 0.5, 0.4);
  const Pose2 boxAt = pose.moved(2.5, 0.4);  // 2.5 m ahead, 0.4 m to the right
  s.objects.push_back(
      makeObject(7, boxMesh(0.25f, 0.3f, 0.2f), poseMat4(boxAt.x(), 0.9, boxAt.z(), 0.3)));
  Renderer r(s, plainConfig(128, 96));
  Observation o;
  r.render(pose, kCamH, o);
  const Aabb box = s.objects[0].bounds;
  const int n = expectIdInsideBox(o, pose, 7, box, 0.02);
  EXPECT_GT(n, 200);
  const IdStats st = idStats(o, 7);
  EXPECT_GT(st.meanU, o.intrinsics.cx);  // right of the centre
  EXPECT_GT(st.meanV, o.intrinsics.cy);  // box centre below the camera: lower half
}

TEST(Renderer, TwoObjectsKeepTheirOwnIds) {
  Scene s = greyScene();
  s.objects.push_back(makeObject(3, boxMesh(0.3f, 0.3f, 0.3f), poseMat4(-0.8, 1.2, -3, 0)));
  s.objects.push_back(makeObject(11, boxMesh(0.3f, 0.5f, 0.3f), poseMat4(0.6, 1.0, -2, 0.5)));
  Renderer r(s, plainConfig());
  Observation o;
  const Pose2 pose;
  r.render(pose, kCamH, o);
  EXPECT_GT(expectIdInsideBox(o, pose, 3, s.objects[0].bounds, 0.02), 50);
  EXPECT_GT(expectIdInsideBox(o, pose, 11, s.objects[1].bounds, 0.02), 50);
  EXPECT_LT(idStats(o, 3).meanU, idStats(o, 11).meanU);
}

TEST(Renderer, NoHitIsZeroAndDepthStopsAtTheFarClip) {
  // A floor running 40 m ahead: below the horizon the analytic floor depth is h fy / (v - cy);
  // rows nearer than farClip show it, rows beyond show nothing.
  Scene s = greyScene();
  Mesh floor;
  const std::array<float, 3> c[4] = {{-20, 0, 1}, {20, 0, 1}, {20, 0, -40}, {-20, 0, -40}};
  addQuad(floor, c, 0);
  s.objects.push_back(makeObject(5, floor));
  RenderConfig cfg = plainConfig(64, 64);
  cfg.farClip = 6.0;
  Renderer r(s, cfg);
  Observation o;
  r.render(Pose2(), kCamH, o);
  const Intrinsics& k = o.intrinsics;
  int nearRows = 0, farRows = 0;
  for (int v = 0; v < 64; ++v) {
    const double z = v > k.cy ? kCamH * k.fy / (v - k.cy) : 1e9;
    for (int u = 0; u < 64; ++u) {
      const std::size_t i = std::size_t(v) * 64 + u;
      ASSERT_LE(o.depth[i], cfg.farClip);
      ASSERT_EQ(o.depth[i] == 0.0f, o.ids[i] == 0u);
      if (z < 0.95 * cfg.farClip) {
        ASSERT_EQ(o.ids[i], 5u);
        ASSERT_NEAR(o.depth[i], z, 0.01 * z);
      } else if (z > 1.05 * cfg.farClip) {
        ASSERT_EQ(o.ids[i], 0u);
        ASSERT_EQ(o.depth[i], 0.0f);
        // No hit shows the sky colour.
        ASSERT_NEAR(o.rgb[i * 3 + 2], std::lround(s.skyColor.b * 255), 1);
      }
    }
    nearRows += z < 0.95 * cfg.farClip;
    farRows += z > 1.05 * cfg.farClip;
  }
  EXPECT_GT(nearRows, 10);
  EXPECT_GT(farRows, 20);  // includes everything above the horizon
}

TEST(Renderer, YawConventionLeftIsMinusXAndTurnLeftIsPlusYaw) {
  Scene s = greyScene();
  s.objects.push_back(makeObject(2, boxMesh(0.2f, 0.2f, 0.2f), poseMat4(-1.5, kCamH, -2.0, 0)));
  s.objects.push_back(makeObject(4, boxMesh(0.2f, 0.2f, 0.2f), poseMat4(-3.0, kCamH, 0.0, 0)));
  Renderer r(s, plainConfig());
  Observation o;
  r.render(Pose2(0, 0, 0), kCamH, o);
  const IdStats left = idStats(o, 2);
  ASSERT_GT(left.count, 0);
  EXPECT_LT(left.meanU, o.intrinsics.cx);
  EXPECT_EQ(idStats(o, 4).count, 0);  // straight to the left: outside the 90° view
  r.render(Pose2(0, 0, deg2rad(90.0)), kCamH, o);
  const IdStats centre = idStats(o, 4);
  ASSERT_GT(centre.count, 0);
  EXPECT_NEAR(centre.meanU, o.intrinsics.cx, 1.0);
  EXPECT_NEAR(centre.meanV, o.intrinsics.cy, 1.0);
  const std::size_t mid = std::size_t(o.height() / 2) * o.width() + o.width() / 2;
  EXPECT_EQ(o.ids[mid], 4u);
  EXPECT_NEAR(o.depth[mid], 3.0 - 0.2, 0.03);  // the box's near face
}

TEST(Renderer, TexturedQuadShowsItsTextureTheRightWayUp) {
  // Image (row 0 on top): top-left red, top-right green, bottom-left blue, bottom-right white.
  Texture t;
  t.name = "quadrants";
  t.width = t.height = 8;
  t.rgba.resize(8 * 8 * 4);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      std::uint8_t* p = &t.rgba[std::size_t(y * 8 + x) * 4];
      const bool top = y < 4, left = x < 4;
      const std::uint8_t rgb[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}};
      const int q = (top ? 0 : 2) + (left ? 0 : 1);
      p[0] = rgb[q][0], p[1] = rgb[q][1], p[2] = rgb[q][2], p[3] = 255;
    }
  Scene s = greyScene();
  s.textures.push_back(t);
  Material m;
  m.name = "textured";
  m.texture = 0;
  s.materials.push_back(m);
  // The quad fills the middle of the view; uv (0,0) at its bottom-left corner.
  s.objects.push_back(makeObject(1, wallMesh(0, float(kCamH), -2, 1, 1, 1)));
  Renderer r(s, plainConfig(128, 128));
  Observation o;
  r.render(Pose2(), kCamH, o);
  const auto px = [&](int u, int v) { return &o.rgb[(std::size_t(v) * 128 + u) * 3]; };
  const auto expectColour = [&](int u, int v, int R, int G, int B) {
    const std::uint8_t* p = px(u, v);
    EXPECT_NEAR(p[0], R, 40) << u << "," << v;
    EXPECT_NEAR(p[1], G, 40) << u << "," << v;
    EXPECT_NEAR(p[2], B, 40) << u << "," << v;
  };
  // The quad spans u, v in about [32, 96): sample the quadrant centres.
  expectColour(48, 48, 255, 0, 0);
  expectColour(80, 48, 0, 255, 0);
  expectColour(48, 80, 0, 0, 255);
  expectColour(80, 80, 255, 255, 255);
}

TEST(Renderer, ProceduralDetailIsObjectSpaceAndSwitchable) {
  Scene s = greyScene();
  s.materials[0].proceduralDetail = true;
  s.objects.push_back(makeObject(1, wallMesh(0, 1, -2, 6, 4)));
  const auto lumaStd = [](const Observation& o) {
    double sum = 0, sq = 0;
    const std::size_t n = o.rgb.size() / 3;
    for (std::size_t i = 0; i < n; ++i) {
      const double y = (o.rgb[i * 3] + o.rgb[i * 3 + 1] + o.rgb[i * 3 + 2]) / 3.0;
      sum += y;
      sq += y * y;
    }
    return std::sqrt(std::max(0.0, sq / n - (sum / n) * (sum / n)));
  };
  RenderConfig off = plainConfig(128, 128);
  RenderConfig on = off;
  on.proceduralDetail = true;
  Observation a, b, c;
  {
    Renderer r(s, off);
    r.render(Pose2(), kCamH, a);
  }
  Renderer r(s, on);
  r.render(Pose2(), kCamH, b);
  r.render(Pose2(), kCamH, c);
  EXPECT_LT(lumaStd(a), 0.5);  // unlit flat wall: uniform
  EXPECT_GT(lumaStd(b), 3.0);
  EXPECT_EQ(b.rgb, c.rgb);
  // Move wall and camera together: the detail rides on the object, so the image is unchanged.
  ASSERT_TRUE(r.setObjectTransform(1, poseMat4(1.25, 0, 0.75, 0)));
  r.render(Pose2(1.25, 0.75, 0), kCamH, c);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < b.rgb.size(); ++i) differ += std::abs(int(b.rgb[i]) - c.rgb[i]) > 2;
  EXPECT_LT(differ, b.rgb.size() / 100);
  // ...whereas moving only the camera sideways shifts the pattern across the image.
  r.setObjectTransform(1, identityMat4());
  r.render(Pose2(0.3, 0, 0), kCamH, c);
  differ = 0;
  for (std::size_t i = 0; i < b.rgb.size(); ++i) differ += std::abs(int(b.rgb[i]) - c.rgb[i]) > 2;
  EXPECT_GT(differ, b.rgb.size() / 10);
}

TEST(Renderer, MovingAddingAndRemovingObjects) {
  Scene s = greyScene();
  s.objects.push_back(makeObject(1, boxMesh(0.25f, 0.25f, 0.25f), poseMat4(-0.8, 1, -3, 0)));
  Renderer r(s, plainConfig());
  Observation o;
  const Pose2 pose;
  r.render(pose, kCamH, o);
  EXPECT_LT(idStats(o, 1).meanU, o.intrinsics.cx);
  ASSERT_TRUE(r.setObjectTransform(1, poseMat4(0.8, 1, -3, 0.7)));
  const Aabb moved = r.objectBounds(1);
  EXPECT_NEAR(0.5 * (moved.lo[0] + moved.hi[0]), 0.8, 1e-5);
  r.render(pose, kCamH, o);
  EXPECT_GT(idStats(o, 1).meanU, o.intrinsics.cx);
  EXPECT_GT(expectIdInsideBox(o, pose, 1, moved, 0.02), 50);
  EXPECT_FALSE(r.setObjectTransform(42, identityMat4()));

  SceneObject added = makeObject(6, boxMesh(0.2f, 0.2f, 0.2f), poseMat4(-0.5, 1.2, -2, 0));
  ASSERT_TRUE(r.addObject(added));
  EXPECT_FALSE(r.addObject(added));  // id taken
  SceneObject badMaterial = makeObject(8, boxMesh(0.2f, 0.2f, 0.2f, 5));
  EXPECT_FALSE(r.addObject(badMaterial));
  r.render(pose, kCamH, o);
  EXPECT_GT(expectIdInsideBox(o, pose, 6, r.objectBounds(6), 0.02), 50);
  ASSERT_TRUE(r.removeObject(1));
  EXPECT_FALSE(r.removeObject(1));
  r.render(pose, kCamH, o);
  EXPECT_EQ(idStats(o, 1).count, 0);
  EXPECT_GT(idStats(o, 6).count, 50);
  EXPECT_FALSE(r.hasObject(1));
}

TEST(Renderer, AddedMaterialWithItsOwnTexture) {
  Scene s = greyScene();
  Renderer r(s, plainConfig(64, 64));
  Texture t;
  t.name = "green";
  t.width = t.height = 2;
  t.rgba = {0, 255, 0, 255, 0, 255, 0, 255, 0, 255, 0, 255, 0, 255, 0, 255};
  Material m;
  m.texture = 0;  // the renderer assigns its own layer
  const int mat = r.addMaterial(m, &t);
  ASSERT_TRUE(r.addObject(makeObject(3, wallMesh(0, float(kCamH), -2, 3, 3, mat))));
  Observation o;
  r.render(Pose2(), kCamH, o);
  const std::uint8_t* p = &o.rgb[(32 * 64 + 32) * 3];
  EXPECT_LT(p[0], 10);
  EXPECT_GT(p[1], 245);
  EXPECT_LT(p[2], 10);
}

TEST(Renderer, ResolutionChangeKeepsTheProjectionConsistent) {
  Scene s = greyScene();
  s.objects.push_back(makeObject(1, wallMesh(0, 1, -2, 10, 5)));
  Renderer r(s, plainConfig(64, 64));
  ASSERT_TRUE(r.setResolution(120, 80));
  EXPECT_FALSE(r.setResolution(0, 80));
  Observation o;
  r.render(Pose2(), kCamH, o);
  ASSERT_EQ(o.width(), 120);
  ASSERT_EQ(o.height(), 80);
  ASSERT_EQ(o.depth.size(), 120u * 80);
  EXPECT_DOUBLE_EQ(o.intrinsics.fx, Intrinsics::fromHfov(120, 80, deg2rad(90.0)).fx);
  for (int v = 0; v < 80; v += 7)
    for (int u = 0; u < 120; u += 7) {
      const Point3 p =
          backProject(o.intrinsics, Pose2(), kCamH, u, v, o.depth[std::size_t(v) * 120 + u]);
      ASSERT_NEAR(p.z, -2.0, 0.02);
    }
  // The wall's top edge (y = 6) is out of view; its bottom edge (y = -4) too: full coverage.
  EXPECT_EQ(idStats(o, 1).count, 120 * 80);
}

TEST(Renderer, RoomLightBrightensTheWallNearIt) {
  // A 1.5 m wall panel just behind and below a room's ceiling light.
  Scene s = greyScene();
  s.objects.push_back(makeObject(1, wallMesh(0, 1.25f, -2, 0.75f, 0.75f)));
  RenderConfig cfg = plainConfig(64, 64);
  cfg.lighting = true;
  const auto meanOnWall = [](const Observation& o) {
    double m = 0;
    int n = 0;
    for (std::size_t i = 0; i < o.ids.size(); ++i)
      if (o.ids[i] == 1) m += o.rgb[i * 3] + o.rgb[i * 3 + 1] + o.rgb[i * 3 + 2], n += 3;
    return n ? m / n : 0.0;
  };
  Observation dark, lit;
  {
    Renderer r(s, cfg);
    r.render(Pose2(), kCamH, dark);
  }
  Room room;
  room.polygon = {{-2, -3}, {2, -3}, {2, 0}, {-2, 0}};  // light at (0, 2.4, -1.5)
  room.ceilingY = 2.5;
  s.rooms.push_back(room);
  Renderer r(s, cfg);
  r.render(Pose2(), kCamH, lit);
  EXPECT_EQ(idStats(lit, 1).count, idStats(dark, 1).count);
  EXPECT_GT(idStats(lit, 1).count, 500);
  EXPECT_GT(meanOnWall(lit), meanOnWall(dark) + 15);
}

TEST(OffscreenContext, CoreProfileOrAClearError) {
  OffscreenContext ctx(4, 4);
  EXPECT_TRUE(ctx.isCurrent());
  EXPECT_NE(ctx.glVersion().find("Core Profile"), std::string::npos) << ctx.glVersion();
  EXPECT_THROW(OffscreenContext(0, 4), std::runtime_error);
}

TEST(RenderConfig, JsonRoundTripAndValidation) {
  RenderConfig a;
  a.width = 128;
  a.height = 96;
  a.hfovDeg = 79.0;
  a.nearClip = 0.1;
  a.farClip = 8.0;
  a.lighting = false;
  a.sunIntensity = 0.4;
  a.roomLightIntensity = 0.7;
  a.roomLightFalloff = 0.2;
  a.maxRoomLights = 3;
  a.proceduralDetail = false;
  a.detailStrength = 0.1;
  a.detailFrequency = 5.0;
  a.simplify = false;
  a.simplifyTargetError = 0.02;
  a.simplifyMinTriangles = 1000;
  a.lodLevels = 2;
  a.lodErrorStep = 3.0;
  a.lodPixelError = 0.5;
  a.textureSize = 128;
  a.glassOpacity = 0.3;
  a.occlusionCulling = false;
  a.detailOctaves = 1;
  RenderConfig b;
  JsonReadContext ctx;
  fromJson(toJson(a), b, ctx);
  EXPECT_TRUE(ctx.warnings.empty());
  EXPECT_EQ(toJson(b), toJson(a));
  EXPECT_EQ(b.height, 96);
  EXPECT_EQ(b.maxRoomLights, 3);
  EXPECT_FALSE(b.simplify);
  EXPECT_DOUBLE_EQ(b.glassOpacity, 0.3);
  EXPECT_EQ(b.lodLevels, 2);
  EXPECT_EQ(b.detailOctaves, 1);
  EXPECT_FALSE(b.occlusionCulling);
  EXPECT_NO_THROW(checkRenderConfig(RenderConfig{}));
  RenderConfig bad;
  bad.farClip = 0.01;
  try {
    checkRenderConfig(bad, "sim.json");
    FAIL() << "expected a LoadError";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.where(), "render.farClip");
  }
  Json j = toJson(RenderConfig{});
  j["width"] = "wide";
  EXPECT_THROW(fromJson(j, b, ctx), LoadError);
  EXPECT_THROW({ Renderer r(Scene{}, bad); }, LoadError);
}
