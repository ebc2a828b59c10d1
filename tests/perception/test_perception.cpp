#include <gtest/gtest.h>

#include "core/common/pose2.h"
#include "core/perception/perception.h"

using namespace toponav;
using namespace toponav::perception;

namespace {

Observation blank(int w, int h) {
  Observation o;
  o.intrinsics = Intrinsics::fromHfov(w, h, deg2rad(90));
  o.rgb.assign(std::size_t(w) * h * 3, 0);
  o.depth.assign(std::size_t(w) * h, 0.0f);
  o.ids.assign(std::size_t(w) * h, 0);
  return o;
}

void fill(Observation& o, int x0, int y0, int x1, int y1, std::uint32_t id, float d,
          std::uint8_t r) {
  for (int v = y0; v < y1; ++v)
    for (int u = x0; u < x1; ++u) {
      const std::size_t i = std::size_t(v) * o.width() + u;
      o.ids[i] = id;
      o.depth[i] = d;
      o.rgb[3 * i] = r;
    }
}

}  // namespace

TEST(Perception, MaskBoxPatchAndMedianPoint) {
  Observation o = blank(80, 60);
  fill(o, 0, 0, 80, 60, 1, 5.0f, 10);  // a wall behind everything
  o.structureIds = {1};
  fill(o, 20, 10, 40, 30, 7, 2.0f, 200);  // object 7: 20 × 20 at 2 m
  fill(o, 22, 12, 24, 14, 7, 9.0f, 200);  // a few outlier depths on it
  fill(o, 70, 50, 73, 53, 9, 3.0f, 50);   // object 9: only 9 pixels
  PerceptionConfig cfg;
  cfg.minPixels = 20;
  const auto objs = perceive(o, cfg);
  ASSERT_EQ(objs.size(), 1u);  // wall is structure, object 9 too small
  const auto& a = objs[0];
  EXPECT_EQ(a.id, 7u);
  EXPECT_EQ(a.pixels, 400);
  EXPECT_EQ(a.box.x0, 20);
  EXPECT_EQ(a.box.y0, 10);
  EXPECT_EQ(a.box.x1, 40);
  EXPECT_EQ(a.box.y1, 30);
  EXPECT_FALSE(a.touchesBorder);
  ASSERT_TRUE(a.hasPoint);
  EXPECT_NEAR(a.point[2], 2.0, 1e-9);  // median ignores the 4 outliers
  // Mask centre pixel (29.5, 19.5) at 2 m.
  double p[3];
  backProject(o.intrinsics, 29.5, 19.5, 2.0, p);
  EXPECT_NEAR(a.point[0], p[0], 0.03);
  EXPECT_NEAR(a.point[1], p[1], 0.03);
  ASSERT_EQ(a.patch.size(), std::size_t(cfg.patchSize * cfg.patchSize * 3));
  EXPECT_EQ(a.patch[0], 200);  // the patch is the object's box
  cfg.minPixels = 5;
  const auto both = perceive(o, cfg);
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[1].id, 9u);
}

TEST(Perception, BorderAndMissingDepth) {
  Observation o = blank(32, 32);
  fill(o, 0, 5, 10, 15, 3, 0.0f, 1);  // no depth at all, touching the left edge
  const auto objs = perceive(o);
  ASSERT_EQ(objs.size(), 1u);
  EXPECT_TRUE(objs[0].touchesBorder);
  EXPECT_FALSE(objs[0].hasPoint);
}

TEST(Perception, BackProjectionMatchesIntrinsics) {
  const Intrinsics k = Intrinsics::fromHfov(100, 50, deg2rad(90));
  EXPECT_NEAR(k.fx, 50.0, 1e-12);
  double p[3];
  backProject(k, k.cx + 50.0, k.cy, 3.0, p);  // 45° right: x = z
  EXPECT_NEAR(p[0], 3.0, 1e-12);
  EXPECT_NEAR(p[1], 0.0, 1e-12);
}

TEST(Perception, ConfigRoundTrip) {
  PerceptionConfig c;
  c.minPixels = 7;
  c.patchSize = 32;
  PerceptionConfig d;
  JsonReadContext ctx;
  fromJson(toJson(c), d, ctx);
  EXPECT_EQ(toJson(d), toJson(c));
  EXPECT_EQ(d.patchSize, 32);
}
