#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/map/depth_free_space.h"
#include "tests/map/box_depth.h"

using namespace toponav;
using namespace toponav::map;
using toponav::test::Box;
using toponav::test::kCamH;
using toponav::test::render;

namespace {

/// The ground point `forward` metres ahead and `right` metres to the right of a camera at `p`,
/// from the convention itself: forward = (-sin psi, -cos psi), right = (cos psi, -sin psi).
Vec2 at(const Pose2& p, double forward, double right) {
  const double s = std::sin(p.yaw()), c = std::cos(p.yaw());
  return {p.x() - forward * s + right * c, p.z() - forward * c - right * s};
}

const Pose2 kCam(1.0, 2.0, deg2rad(90.0));  // looking along -x

}  // namespace

TEST(DepthFreeSpace, OpenFloorShowsNodesAheadClear) {
  const Observation obs = render(64, {});
  const DepthFreeSpace fs(obs, kCam);
  EXPECT_TRUE(fs.clear(kCam.position(), at(kCam, 1.0, 0.0)));
  EXPECT_TRUE(fs.clear(kCam.position(), at(kCam, 0.6, 0.2)));
  EXPECT_TRUE(fs.clear(kCam.position(), at(kCam, 0.7, -0.3)));
  EXPECT_TRUE(fs.clear(kCam.position(), at(kCam, 3.0, 1.0)));
}

TEST(DepthFreeSpace, WhatTheCameraCannotSeeIsNotClear) {
  const Observation obs = render(64, {});
  const DepthFreeSpace fs(obs, kCam);
  EXPECT_FALSE(fs.clear(kCam.position(), at(kCam, -1.0, 0.0)));  // behind
  EXPECT_FALSE(fs.clear(kCam.position(), at(kCam, 0.0, 1.0)));   // beside
  EXPECT_FALSE(fs.clear(kCam.position(), at(kCam, 0.5, 0.7)));   // outside the 90° view
  EXPECT_FALSE(fs.clear(kCam.position(), at(kCam, 1.0, 0.95)));  // body's edge leaves the view
  EXPECT_FALSE(fs.clear(kCam.position(), at(kCam, 0.2, 0.0)));   // nearer than minDistance
  Observation noDepth = obs;
  noDepth.depth.clear();
  EXPECT_FALSE(DepthFreeSpace(noDepth, kCam).clear(kCam.position(), at(kCam, 1.0, 0.0)));
}

TEST(DepthFreeSpace, AWallAtHalfAMetreBlocksANodeBeyondIt) {
  const Observation obs = render(64, {{-10, 10, 0.5, 0.6, 3.0}});
  ASSERT_NEAR(obs.depth[32 * 64 + 32], 0.5, 1e-6);  // the wall fills the view
  ASSERT_NEAR(obs.depth[63 * 64 + 0], 0.5, 1e-6);
  const DepthFreeSpace fs(obs, kCam);
  EXPECT_FALSE(fs.clear(kCam.position(), at(kCam, 1.0, 0.0)));
  EXPECT_FALSE(fs.clear(kCam.position(), at(kCam, 0.7, 0.2)));
  // A node in front of the wall is not blocked by what lies behind it.
  EXPECT_TRUE(fs.clear(kCam.position(), at(kCam, 0.35, 0.0)));
}

TEST(DepthFreeSpace, LeftAndRightFollowThePoseConvention) {
  // An obstacle covering only the camera's right half (x > 0.05 at 0.6 m ahead).
  const Observation obs = render(64, {{0.05, 10, 0.6, 0.7, 3.0}});
  ASSERT_GT(obs.depth[32 * 64 + 60], 0.0f);
  ASSERT_NEAR(obs.depth[32 * 64 + 60], 0.6, 1e-6);  // right columns see it
  for (const Pose2& cam : {kCam, Pose2(-3, 0.5, deg2rad(-35)), Pose2()}) {
    const DepthFreeSpace fs(obs, cam);
    EXPECT_TRUE(fs.clear(cam.position(), at(cam, 1.0, -0.4))) << cam;  // ahead left
    EXPECT_FALSE(fs.clear(cam.position(), at(cam, 1.0, 0.4))) << cam;  // ahead right
    EXPECT_FALSE(fs.clear(cam.position(), at(cam, 1.0, 0.0))) << cam;  // the body reaches it
  }
}

TEST(DepthFreeSpace, AnObstacleAtTheBodysEdgeBlocks) {
  const double r = ActionSpace().agentRadius;
  // Thin poles 0.6 m ahead on the way to a node 1.0 m ahead: one just inside the body's
  // half-width, one just outside it.
  const Box inside{r - 0.05, r - 0.01, 0.6, 0.64, 1.0};
  const Box outside{r + 0.04, r + 0.08, 0.6, 0.64, 1.0};
  for (int size : {64, 128}) {
    const Vec2 to = at(kCam, 1.0, 0.0);
    EXPECT_FALSE(DepthFreeSpace(render(size, {inside}), kCam).clear(kCam.position(), to));
    EXPECT_TRUE(DepthFreeSpace(render(size, {outside}), kCam).clear(kCam.position(), to));
    // Mirrored to the left side.
    const Box insideL{-inside.x1, -inside.x0, 0.6, 0.64, 1.0};
    EXPECT_FALSE(DepthFreeSpace(render(size, {insideL}), kCam).clear(kCam.position(), to));
  }
}

TEST(DepthFreeSpace, FloorClearanceAndBodyHeightBoundTheTestedVolume) {
  const Vec2 to = at(kCam, 2.0, 0.0);
  // A 3 cm sill lies under the floor clearance; a 30 cm box blocks.
  EXPECT_TRUE(
      DepthFreeSpace(render(128, {{-0.5, 0.5, 1.5, 1.6, 0.03}}), kCam).clear(kCam.position(), to));
  EXPECT_FALSE(
      DepthFreeSpace(render(128, {{-0.5, 0.5, 1.5, 1.6, 0.3}}), kCam).clear(kCam.position(), to));
  // Something hanging above the body (a shelf from 1.7 m up) does not block; down to 1.2 m it does.
  auto hanging = [](double bottom) {
    Observation o = render(128, {});
    const Intrinsics& k = o.intrinsics;
    for (int v = 0; v < k.height; ++v)
      for (int u = 0; u < k.width; ++u) {
        const double a = (u - k.cx) / k.fx, b = (v - k.cy) / k.fy;
        const double t = 1.0;  // the shelf's front face, 1 m ahead, 1 m wide
        const double h = kCamH - b * t;
        if (std::abs(a * t) <= 0.5 && h >= bottom && h <= 2.5)
          o.depth[static_cast<std::size_t>(v) * k.width + u] = static_cast<float>(t);
      }
    return o;
  };
  const Observation high = hanging(1.7), low = hanging(1.2);
  EXPECT_TRUE(DepthFreeSpace(high, kCam).clear(kCam.position(), to));
  EXPECT_FALSE(DepthFreeSpace(low, kCam).clear(kCam.position(), to));
}

TEST(DepthFreeSpace, ConfigRoundTripsThroughJson) {
  DepthFreeSpaceConfig c;
  c.agentHeight = 1.1;
  c.margin = 0.05;
  c.minDistance = 0.4;
  c.floorClearance = 0.02;
  const Json j = toJson(c);
  DepthFreeSpaceConfig back;
  JsonReadContext ctx;
  fromJson(j, back, ctx);
  EXPECT_TRUE(ctx.warnings.empty());
  EXPECT_EQ(back.agentHeight, c.agentHeight);
  EXPECT_EQ(back.margin, c.margin);
  EXPECT_EQ(back.minDistance, c.minDistance);
  EXPECT_EQ(back.floorClearance, c.floorClearance);
  EXPECT_EQ(toJson(back), j);
}
